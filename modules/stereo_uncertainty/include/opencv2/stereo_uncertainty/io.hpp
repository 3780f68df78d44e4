// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_IO_HPP
#define OPENCV_STEREO_UNCERTAINTY_IO_HPP

#include <vector>

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty/models.hpp"

namespace cv {
namespace stereo_uncertainty {

//! @addtogroup stereo_uncertainty_io
//! @{

/** @brief A model together with what is known of its errors, as read from a calibration file.
 */
struct CV_EXPORTS_W_SIMPLE Calibration
{
    CV_WRAP Calibration() {}
    //! The image formation model.
    CV_PROP_RW Ptr<ImageFormationModel> model;
    /** Calibration covariance Sigma_k, numParams() x numParams() CV_64F in the model's paramNames() order,
    or empty when the file gives none. */
    CV_PROP_RW Mat paramCovariance;
    /** Image-point covariance Sigma_p of one world point's stacked image points (u0, v0, u1, v1, ...),
    2N x 2N CV_64F, or empty when the file gives none. */
    CV_PROP_RW Mat imagePointCovariance;
};

/** @brief Reads a calibration through cv::FileStorage (XML, YAML or JSON alike).

@param source one of:
- a built-in name (see builtinModelNames());
- the module's own file (a top-level node `model`: "pinhole_rig" or "prism"), which may also hold the
  calibration covariance and the image-point error;
- the pair written by OpenCV's samples/cpp/stereo_calib.cpp, as "intrinsics.yml,extrinsics.yml"
  (M1 D1 M2 D2 and R T ...), or one file holding all of those nodes;
- a single camera written by OpenCV's samples/cpp/calibration.cpp (camera_matrix, distortion_coefficients,
  image_width, image_height), read as a one-view rig.
@throws cv::Exception whose message names the file, the node and what was expected, for a missing file,
a missing or malformed node, a distortion vector of an invalid length, an R that is not a rotation to 1e-6,
or a non-positive focal length.
 */
CV_EXPORTS_W Calibration readCalibration(const String& source);

/** @brief Writes a calibration in the module's own format (by extension: .yml/.yaml, .xml or .json).
The file is written to a temporary name and renamed, so a failure never leaves a half-written file.
 */
CV_EXPORTS_W void writeCalibration(const String& filename, const Calibration& calibration);

//! Reads only the model of readCalibration(source).
CV_EXPORTS_W Ptr<ImageFormationModel> readModel(const String& source);

/** @brief A built-in model by name: "paper-rig" (the two-camera rig of section 3 of @cite Gorevoy2018) or
"paper-endoscope" (the canonical prism endoscope). Throws StsBadArg for an unknown name.
 */
CV_EXPORTS_W Ptr<ImageFormationModel> builtinModel(const String& name);

//! Names accepted by builtinModel().
CV_EXPORTS_W std::vector<String> builtinModelNames();

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_IO_HPP
