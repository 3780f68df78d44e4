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
    2N x 2N CV_64F (px^2), or empty when the file gives none. */
    CV_PROP_RW Mat imagePointCovariance;
    /** The length unit of the model's lengths (translations, world points), as the file states it in its
    optional top-level string node `unit` (e.g. "mm"; "mm" for the built-in systems), or empty when it does not:
    then lengths are in the unit of the calibration target's square size (OpenCV's stereo_calib.cpp writes no
    unit; with its default square size 1 its lengths are chessboard squares). */
    CV_PROP_RW String unit;
};

/** @brief Reads a calibration through cv::FileStorage (XML, YAML or JSON alike; the format is detected from
the file's content).

@param source one of the following, tried in this order:
- **a built-in name** (builtinModelNames(), see builtinModel()). Both covariances are empty.
- **two file names separated by a comma**, "intrinsics.yml,extrinsics.yml" (spaces around the names are
  ignored): the pair written by OpenCV's samples/cpp/stereo_calib.cpp. The first file holds `M1 D1 M2 D2`, the
  second `R T` (and `R1 R2 P1 P2 Q`, which are not needed and not read); a node missing from its usual file is
  also looked for in the other one. The rig is PinholeRigModel::create(M1, D1, M2, D2, imageSize, R, T): the
  world frame is camera 1's, x2 = R x1 + T (mm, or whatever length unit the calibration target used).
  stereo_calib.cpp writes no image size: `image_width` and `image_height` (integers), or `imageSize` (a
  sequence [width, height] as cv::FileStorage writes a cv::Size), are read from either file when present,
  otherwise the image size is empty (Size()). Both covariances are empty.
- **one file name.** Its top-level nodes decide how it is read:
  - a node `model`: the module's own format (below);
  - else a node `M1`: all the nodes of the stereo_calib.cpp pair in one file;
  - else a node `camera_matrix`: a single camera written by OpenCV's samples/cpp/calibration.cpp
    (`camera_matrix`, `distortion_coefficients`, optional `image_width`, `image_height`; the other nodes it
    writes are ignored), read as a one-view PinholeRigModel whose world frame is the camera frame.

Matrices are nodes as cv::FileStorage writes a cv::Mat (type_id opencv-matrix), 1-channel CV_64F (CV_32F is
accepted and converted); a vector may also be written as a plain sequence of numbers. Camera matrices are
3x3 [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0 (px). A distortion vector (D1, D2, distortion_coefficients) is
a row or a column of 4, 5, 8, 12 or 14 coefficients in OpenCV's order, or an empty matrix for none. R is a
3x3 rotation (R^T R = I to 1e-6, det R > 0) or a 3x1/1x3 rotation vector; T is 3x1 or 1x3.

**The module's own format** (written by writeCalibration()). Top-level nodes:
- `model` (string, required): the model type. "pinhole_rig": the model is PinholeRigModel::create() followed by
  its read() on the file's root node, which reads the sequence `views`; each view is a map of `image_width`,
  `image_height`, `camera_matrix`, `distortion_coefficients`, `rotation` (3x3) or `rotation_vector` (3x1) and
  `translation` (3x1, mm) of viewFromWorld (x_view = R X_world + t). "prism": the prism model (PrismModel).
- `param_names` (optional sequence of strings): the model's paramNames(), in order. When present it must match
  the model exactly; writeCalibration() writes it next to the calibration covariance so that the file says
  which parameter each row refers to.
- the calibration covariance Sigma_k, optional, given by at most one of:
  - `calibration_covariance`: numParams() x numParams(), symmetric positive semi-definite, in paramNames() order;
  - `calibration_std_deviations`: numParams() standard deviations (>= 0) in paramNames() order, Sigma_k their
    squares on the diagonal;
  - `intrinsics_std_deviations` and/or `extrinsics_std_deviations` (pinhole rigs): a sequence with one vector
    per view. An intrinsics vector has the 18 entries of cv::calibrateCameraExtended's stdDeviationsIntrinsics,
    (fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6, s1, s2, s3, s4, taux, tauy); each is mapped onto the view's
    parameter of that name, and the entries of coefficients the view does not have must be 0. An extrinsics
    vector has 6 entries (rx, ry, rz in rad, tx, ty, tz in mm) of the view's pose (the order of
    stdDeviationsExtrinsics). The skew and the poses of views not covered get 0. Sigma_k is diagonal.
- `unit` (optional string, in every format read here): the length unit (Calibration::unit).
- the image-point covariance Sigma_p, optional, given by at most one of:
  - `image_point_sigma`: a number sigma_p > 0 (px), Sigma_p = sigma_p^2 I (2N x 2N);
  - `image_point_covariance`: 2N x 2N symmetric positive definite (px^2), order (u0, v0, u1, v1, ...).

@return the calibration. paramCovariance and imagePointCovariance are empty when the source gives none.
@throws cv::Exception whose message starts with the file name (or the source for a built-in name), names the
node and says what was expected and what was found, e.g. "extrinsics.yml: node 'T' must be a 3x1 or 1x3
CV_64F matrix, got 2x1 CV_64F". Codes: StsObjectNotFound for a file that cannot be opened (or a source that is
neither a file nor a built-in name); StsParseError for a file that is not XML/YAML/JSON, a missing node, or a
node of the wrong kind, shape or type (including a distortion vector of an invalid length); StsBadArg for an
invalid value (an R that is not a rotation, a non-positive focal length, a non-finite entry, a covariance that
is not symmetric PSD, a negative standard deviation, an unknown `model` value). Errors thrown by a model's
read() are rethrown with the file name prefixed.
@sa writeCalibration, builtinModel
 */
CV_EXPORTS_W Calibration readCalibration(const String& source);

/** @brief Writes a calibration in the module's own format (see readCalibration()).

The format follows the extension: .yml or .yaml (YAML), .xml (XML), .json (JSON). YAML and XML files start
with a comment naming the format; JSON files get no comment (JSON has none).
The nodes written are the model's own (its Algorithm::write(), which writes the type node `model` and, for a
pinhole rig, `views`), then, when paramCovariance is not empty, `param_names` and either
`calibration_std_deviations` (when paramCovariance is diagonal and every variance is the square of its square
root in double precision, so that reading it back gives the same bits) or else `calibration_covariance`; then,
when imagePointCovariance is not empty, `image_point_sigma` (when it is sigma^2 I under the same condition) or
else `image_point_covariance`. Numbers are written with 17 significant digits: readCalibration() gives back
the covariances bit for bit, and the model as its write() and read() reproduce it (a pinhole rig writes each
view's rotation as a 3x3 matrix, so its rotation vector comes back to about 1e-16 rad).

The file is first written to a temporary file in the same directory, which is then renamed to filename
(replacing an existing file), so a failure never leaves a half-written or a temporary file behind and an
existing file is either kept or replaced as a whole.

@param filename the file to write; its extension selects the format.
@param calibration the calibration; the model must be of a type readCalibration() knows ("pinhole_rig" or
"prism"); a non-empty paramCovariance must be numParams() x numParams() symmetric PSD, a non-empty
imagePointCovariance 2N x 2N symmetric positive definite.
@throws cv::Exception (StsBadArg) for an unknown extension, an empty or unknown model, or a covariance of the
wrong size or not symmetric PSD; (StsError) when the file cannot be created or renamed (e.g. its directory does
not exist), with the file name in the message.
 */
CV_EXPORTS_W void writeCalibration(const String& filename, const Calibration& calibration);

//! Reads only the model: readCalibration(source).model. Throws as readCalibration().
CV_EXPORTS_W Ptr<ImageFormationModel> readModel(const String& source);

/** @brief A built-in model by name.

- "paper-rig": the two-camera rig of section 3 of @cite Gorevoy2018, a PinholeRigModel. Both cameras: 1600x1200
  px, fx = fy = 25 mm / 6 um = 25/0.006 px, cx = 800, cy = 600, skew 0, distortion (k1, k2, p1, p2, k3) =
  (0.1, 0, 0, 0, 0). The world frame is camera 1's (view 0). Camera 2 (view 1) is centred at (200, 0, 0) mm and
  turned by 0.1 rad about the y axis toward camera 1: R = Ry(0.1) = [cos 0.1, 0, sin 0.1; 0, 1, 0; -sin 0.1, 0,
  cos 0.1], T = -R (200, 0, 0)^T, x2 = R x1 + T.
- "paper-endoscope": the canonical prism endoscope of the project's specification, PrismModel::create() with
  the default PrismModel::Geometry() (see PrismModel).

@throws cv::Exception (StsBadArg) for an unknown name; the message lists the accepted names.
 */
CV_EXPORTS_W Ptr<ImageFormationModel> builtinModel(const String& name);

//! Names accepted by builtinModel() (and by readCalibration() as a source).
CV_EXPORTS_W std::vector<String> builtinModelNames();

/** @brief Reads a calibration covariance Sigma_k for a model from a file (XML, YAML or JSON): the nodes of the
module's format, `calibration_covariance` (numParams x numParams), `calibration_std_deviations` (numParams
values) or `intrinsics_std_deviations`/`extrinsics_std_deviations` (per view), as readCalibration() does. A
calibration file of the module's format itself works.
@throws cv::Exception naming the file and node when none of them is present or one is malformed. */
CV_EXPORTS_W Mat readParamCovariance(const String& filename, const Ptr<ImageFormationModel>& model);

/** @brief Reads the image-point error of a model with numViews views from a file: `image_point_sigma`
(px, giving sigma^2 I) or `image_point_covariance` (2N x 2N, px^2), as readCalibration() does.
@throws cv::Exception naming the file and node when neither is present or one is malformed. */
CV_EXPORTS_W Mat readImagePointCovariance(const String& filename, int numViews);

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_IO_HPP
