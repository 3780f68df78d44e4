// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The tool's subcommands. Each takes the arguments after its name, returns the process exit status, and
// throws UsageError (or cv::Exception) for anything the user must fix; main() turns those into one line on
// stderr and exit status 2.
#ifndef STEREO_UNCERTAINTY_TOOL_COMMANDS_HPP
#define STEREO_UNCERTAINTY_TOOL_COMMANDS_HPP

#include <string>

#include "opencv2/stereo_uncertainty.hpp"

namespace su_tool {

int cmdProject(int argc, char** argv);
int cmdTriangulate(int argc, char** argv);
int cmdDemo(int argc, char** argv);
int cmdPoint(int argc, char** argv);
int cmdMeasure(int argc, char** argv);
int cmdSweep(int argc, char** argv);
int cmdDesign(int argc, char** argv);
int cmdCorners(int argc, char** argv);
int cmdCalibrate(int argc, char** argv);

//! The stacked image points (1 x 2N) of a world point; throws UsageError naming `what` when a view does not see it.
cv::Mat imagePointsOrFail(const cv::stereo_uncertainty::ImageFormationModel& model, const cv::Vec3d& X,
                          const std::string& what);

//! The calibration named by --calib (a built-in name, a file, or "intrinsics.yml,extrinsics.yml").
cv::stereo_uncertainty::Calibration loadCalibration(const std::string& source);

/** The length unit of a calibration, for printed tables: the unit it states (Calibration::unit; "mm" for the
built-in systems), else "the calibration's unit" (its lengths are in the unit of its target's square size). */
std::string lengthUnit(const cv::stereo_uncertainty::Calibration& calib);
/** A measurement's unit() with its lengths in the calibration's unit: "mm", "mm^2" when the file says mm (and for
the built-ins), its unit node otherwise ("in", "in^2"); when the file states none, "the calibration's unit",
"(the calibration's unit)^2" on the terminal and "calibration_unit", "calibration_unit^2" in output files; "rad"
stays. */
std::string measurementUnit(const cv::stereo_uncertainty::Measurement& m, const cv::stereo_uncertainty::Calibration& calib,
                            bool inFile);

//! The help line shared by every --calib option.
extern const char* const kCalibHelp;

}  // namespace su_tool

#endif
