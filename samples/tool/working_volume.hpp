// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Where a system can measure: the field every view sees, and the grids of the `sweep` subcommand.
#ifndef STEREO_UNCERTAINTY_TOOL_WORKING_VOLUME_HPP
#define STEREO_UNCERTAINTY_TOOL_WORKING_VOLUME_HPP

#include <string>
#include <vector>

#include "opencv2/stereo_uncertainty.hpp"

namespace su_tool {

/** The x-range of the field that every view sees at depth z (world frame, at height y), scanned in steps of
z/1000 over |x| <= 2z; false when no view sees a common point there. */
bool commonFieldAtDepth(const cv::stereo_uncertainty::ImageFormationModel& model, double z, double y, double& xmin,
                        double& xmax);

/** The working range of a system, from its calibration, in the calibration's length unit: for a pinhole rig
(PinholeRigModel) the depths 5, 10 and 15 baselines in front of view 0 (the largest distance between two
projection centres; 1000, 2000, 3000 mm for the paper's 200 mm rig, 16.7, 33.4, 50.1 squares for OpenCV's
stereo_calib sample); for any other model (the prism endoscope) the paper's 10, 25 and 40 mm. */
std::vector<double> workingDepths(const cv::stereo_uncertainty::ImageFormationModel& model);

/** Values of "start:stop:step" (stop included when reached to 1e-9 of a step) or a comma-separated list;
every value finite; throws UsageError naming `what`. */
std::vector<double> parseRangeOrList(const std::string& text, const std::string& what);

}  // namespace su_tool

#endif
