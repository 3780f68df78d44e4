// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The fuzz targets: every parser of the module and of the tool. Each target takes arbitrary bytes and must
// end normally or with the parser's own error (cv::Exception from the module, su_tool::UsageError from the
// tool); anything else (a crash, a leak, a hang, another exception) is a finding. They are built twice: with
// libFuzzer (fuzz_<target>, -DSU_BUILD_FUZZERS=ON, clang) and with a replay driver (fuzz_replay_<target>)
// that runs the committed regression inputs in fuzz/regressions/<target>/ as ordinary tests.
#ifndef STEREO_UNCERTAINTY_FUZZ_TARGETS_HPP
#define STEREO_UNCERTAINTY_FUZZ_TARGETS_HPP

#include <cstddef>
#include <cstdint>

namespace su_fuzz {

/** The calibration readers: the bytes become one file (module YAML/XML/JSON incl. prism, calibration.cpp,
stereo_calib in one file) or, split at the first 0xFF byte, an intrinsics,extrinsics pair, read by
readCalibration(); a model read successfully is then used once (project, backproject, write). */
int calibration(const uint8_t* data, size_t size);

/** The covariance readers readParamCovariance() and readImagePointCovariance() on the paper rig. */
int covariance(const uint8_t* data, size_t size);

/** The tool's CSV reader (readCsvTable) with the columns of `project` and of `triangulate`. */
int csvTable(const uint8_t* data, size_t size);

/** The tool's option parsing: the bytes split at '\0' are argv for an option set like the subcommands',
then every value is read as a number, integer, point, range or list. */
int options(const uint8_t* data, size_t size);

}  // namespace su_fuzz

#endif
