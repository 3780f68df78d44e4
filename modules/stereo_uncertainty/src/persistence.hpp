// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The one set of cv::FileNode readers of the module: the calibration files (io.cpp) and the models' read()
// (pinhole_rig_model.cpp, prism_model.cpp) read every node through these, with one error style:
//
//     "<file>: node '<name>' must be <expected>, got <what was found>"
//     "<file>: missing node '<name>' (expected <expected>)"
//
// `name` is the node's path as the user wrote it ("T", "views[1].camera_matrix", "camera.fx"). The "<file>: "
// prefix is left out when `file` is empty: a model's read() gets a FileNode, not a file, and readCalibration()
// prefixes the file name to what the model throws. A value check that the model's factory makes on its
// arguments ("<arg> must be a rotation matrix ...") reads the same when given the argument name
// nodeName(name) = "node '<name>'".
#ifndef OPENCV_STEREO_UNCERTAINTY_PERSISTENCE_HPP
#define OPENCV_STEREO_UNCERTAINTY_PERSISTENCE_HPP

#include <vector>

#include "opencv2/core.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

//! "node '<name>'": the argument name under which a node's value is checked.
String nodeName(const String& name);

//! How the error messages describe a node: "the integer 3", "the string \"x\"", "a sequence of 2 element(s)", ...
String describeNode(const FileNode& n);

//! An integer or a real number.
bool isNumber(const FileNode& n);

//! The node is absent (or empty).
bool isMissing(const FileNode& n);

//! Throws `code` with "<file>: <message>" (just the message when file is empty).
CV_NORETURN void fileError(int code, const String& file, const String& message);

//! Throws StsParseError "<file>: node '<name>' must be <expected>, got <describeNode(n)>".
CV_NORETURN void wrongNode(const String& file, const FileNode& n, const String& name, const String& expected);

//! Throws StsParseError "<file>: missing node '<name>' (expected <expected>)".
CV_NORETURN void missingNode(const String& file, const String& name, const String& expected);

//! parent[key], which must be present; `name` is its path for the message.
FileNode requireNode(const String& file, const FileNode& parent, const char* key, const String& name,
                     const String& expected);

/** A matrix node: cv::FileStorage's opencv-matrix, or a plain sequence of numbers read as a column. Returns a
1-channel CV_64F matrix (CV_32F converted; 0x0 for an empty one) with finite entries. */
Mat readMatrix(const String& file, const FileNode& n, const String& name, const String& expected);

//! A rows x cols matrix node ("a RxC CV_64F matrix").
Mat readFixedMatrix(const String& file, const FileNode& n, const String& name, int rows, int cols);

/** A vector node: a row or a column whose length is one of `lengths` (0 for an empty matrix, when listed),
returned as a column. */
Mat readVector(const String& file, const FileNode& n, const String& name, const std::vector<int>& lengths,
               const String& expected);

//! A number node.
double readNumber(const String& file, const FileNode& n, const String& name, const String& expected = "a number");

//! An integer node.
int readInt(const String& file, const FileNode& n, const String& name, const String& expected = "an integer");

//! An integer node > 0.
int readPositiveInt(const String& file, const FileNode& n, const String& name);

//! A map node; `expected` says what it holds ("a map (normal, d)").
void checkMap(const String& file, const FileNode& n, const String& name, const String& expected);

/** Algorithm::save() for the module's models: writes a.write() at the root of the file (the module's format).
The default save() nests it under getDefaultName(), which FileStorage rejects as a key (it contains a '.'). */
void saveAtRoot(const Algorithm& a, const String& filename);

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_PERSISTENCE_HPP
