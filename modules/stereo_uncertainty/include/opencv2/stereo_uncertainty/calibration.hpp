// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_CALIBRATION_HPP
#define OPENCV_STEREO_UNCERTAINTY_CALIBRATION_HPP

#include <vector>

#include "opencv2/core.hpp"
#include "opencv2/calib3d.hpp"
#include "opencv2/stereo_uncertainty/models.hpp"

namespace cv {
namespace stereo_uncertainty {

//! @addtogroup stereo_uncertainty_calibration
//! @{

/** @brief How calibrateStereoRig() estimates the calibration covariance it returns in
StereoRigCalibration::paramCovariance.
 */
enum CalibrationCovarianceMethod
{
    /** CALIB_COVARIANCE_JACKKNIFE with 8 or more board views (pairs), CALIB_COVARIANCE_ANALYTIC with fewer: the
    jackknife needs many views to be a stable estimate, and with many it is the honest one (see below). */
    CALIB_COVARIANCE_AUTO = -1,
    /** \f$s^2 (J^T J)^{-1}\f$ of the joint bundle adjustment (J the Jacobian of the reprojection residuals with
    respect to every free parameter, s^2 the residual variance with its degrees of freedom), marginalized onto
    the rig. Exact for independent, identically distributed corner errors; too small when the errors of one
    view are correlated (board non-flatness, print errors, blur), as they are on real images. */
    CALIB_COVARIANCE_ANALYTIC = 0,
    /** The delete-one-view jackknife: the bundle adjustment is re-solved without each view in turn (started
    from the full solution), \f$\Sigma = \frac{n-1}{n}\sum_i (k_{(i)} - \bar k)(k_{(i)} - \bar k)^T\f$. It
    treats each view as one independent sample, so it captures errors that are correlated within a view. */
    CALIB_COVARIANCE_JACKKNIFE = 1
};

/** @brief Everything calibrateStereoRig() returns besides the in/out camera matrices, distortion, R and T.

Lengths (T, the board poses, Sigma_k's translation entries) are in the unit of objectPoints (e.g. board squares
or mm); angles in rad; pixels px. Sigma_k is in the rig's PinholeRigModel::paramNames() order (view-major:
fx fy cx cy skew, the distortion coefficients, rx ry rz, tx ty tz), with zero rows and columns for every
parameter the calibration did not estimate: camera 1's pose (the world frame), the skew (OpenCV's model has
none), and whatever `flags` fix. Parameters tied by the flags (CALIB_SAME_FOCAL_LENGTH, CALIB_FIX_ASPECT_RATIO)
are fully correlated in it.
 */
struct CV_EXPORTS_W_SIMPLE StereoRigCalibration
{
    CV_WRAP StereoRigCalibration() : rms(0), residualSigma(0), degreesOfFreedom(0), covarianceMethod(0),
        imagePointSigma(0), imagePointSigmaDof(0), leftRightCorrelation(0), iterations(0) {}
    //! The calibrated rig: world frame = camera 1's frame (view 0), x2 = R x1 + T.
    CV_PROP_RW Ptr<PinholeRigModel> rig;
    /** RMS reprojection error as OpenCV reports it, \f$\sqrt{\sum |r|^2 / \text{observations}}\f$ over the
    corner observations used (outliers left out), px. */
    CV_PROP_RW double rms;
    /** s, the residual standard deviation per image coordinate of the bundle adjustment, px:
    \f$s^2 = \sum r^2 / (m - p)\f$, m residual coordinates, p free parameters (rig and board poses). */
    CV_PROP_RW double residualSigma;
    //! m - p, the degrees of freedom of s^2.
    CV_PROP_RW int degreesOfFreedom;
    //! The #CalibrationCovarianceMethod of paramCovariance (AUTO resolved).
    CV_PROP_RW int covarianceMethod;
    //! Sigma_k by covarianceMethod: numParams() x numParams() CV_64F, paramNames() order.
    CV_PROP_RW Mat paramCovariance;
    //! Sigma_k by CALIB_COVARIANCE_ANALYTIC (always computed).
    CV_PROP_RW Mat paramCovarianceAnalytic;
    //! Sigma_k by CALIB_COVARIANCE_JACKKNIFE (computed when it is requested or chosen by AUTO, else empty).
    CV_PROP_RW Mat paramCovarianceJackknife;
    /** sigma_p, the image noise of triangulation, px: the part of the residuals that differs between the two
    images of a view, \f$\sigma_p^2 = \sum_c |r_{1,c} - r_{2,c}|^2 / (2\,\mathrm{dof}_p)\f$ over the corners c
    used in both images. Its assumption: a corner's residual in image i is \f$b_c + n_{i,c}\f$, with b_c common
    to both images (the board's non-flatness and print errors move the physical corner, which both cameras
    see) and n_{i,c} independent image noise of variance sigma_p^2 per coordinate. b_c shifts a triangulated
    point along the board (it is part of the scene, not of its measurement), so only the n's act as
    triangulation noise. dof_p is exact for the linearized fit: \f$2\,\mathrm{dof}_p = \mathrm{tr}(D(I - H)D^T)\f$
    with D the left-minus-right difference operator and H the hat matrix of the bundle adjustment, so that
    E[sigma_p^2] = sigma_p^2 when b = 0 (a model-exact rig). */
    CV_PROP_RW double imagePointSigma;
    //! dof_p of imagePointSigma (about 2 per corner used in both images).
    CV_PROP_RW double imagePointSigmaDof;
    /** Correlation of the two images' residuals of the same corner (pooled over u and v and every view):
    about 0 for independent image noise; clearly positive when the board itself is not the model's plane. */
    CV_PROP_RW double leftRightCorrelation;
    //! Board pose of each view in camera 1's frame: x_cam1 = R(rvecs[i]) X_board + tvecs[i].
    std::vector<Vec3d> rvecs;  // not wrapped: the Python generator has no vector_Vec3d
    //! See rvecs; the unit of objectPoints.
    std::vector<Vec3d> tvecs;
    /** Per view, RMS reprojection error in camera 1 and camera 2 over the observations used (N x 2 CV_64F, px),
    as cv::stereoCalibrate's perViewErrors. */
    CV_PROP_RW Mat perViewErrors;
    /** Per view, the RMS of the view's pose fit over both images (N x 1 CV_64F, px; outliers left out): the
    residuals of its corners once the rig is fixed and only its board pose is fitted (which is what the joint
    solution gives). */
    CV_PROP_RW Mat poseFitRms;
    //! Per view, the number of corner observations (one corner in one image) left out as outliers.
    CV_PROP_RW std::vector<int> numOutliers;
    /** Per view, 1 when its poseFitRms exceeds 1.3 times the median over the views, or more than 10% of its
    observations are outliers: a view that does not fit the rig (e.g. images not taken at the same instant, a
    moved board). Suspect views are kept in the calibration: re-run without them. */
    CV_PROP_RW std::vector<int> suspect;
    /** Per view and corner, 1 for an observation left out as an outlier: N x (2 * numCorners) CV_8U, columns
    (camera 1 corners 0..n-1, camera 2 corners 0..n-1). */
    CV_PROP_RW Mat outlierMask;
    /** cv::calibrateCameraExtended's stdDeviationsIntrinsics of each camera at its start calibration: 2 x 18
    CV_64F (fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6, s1, s2, s3, s4, taux, tauy), or empty when the
    intrinsics were given (CALIB_USE_INTRINSIC_GUESS or CALIB_FIX_INTRINSIC). What OpenCV alone offers: diagonal,
    one camera at a time, and without R and T. */
    CV_PROP_RW Mat opencvStdDeviationsIntrinsics;
    //! Levenberg-Marquardt iterations of the final bundle adjustment.
    CV_PROP_RW int iterations;
};

/** @brief Calibrates a two-camera rig from views of a planar target, with the full covariance of its calibration
parameters (Sigma_k, in PinholeRigModel::paramNames() order) and the image noise sigma_p, so that the error
propagation of this module can use both.

The arguments are those of cv::stereoCalibrate, in its order and with its meaning.

**Algorithm.**
1. Start: cv::calibrateCameraExtended for each camera (unless CALIB_USE_INTRINSIC_GUESS or CALIB_FIX_INTRINSIC:
   then the given camera matrices and distortion are the start), then cv::stereoCalibrate with the same flags
   (unless CALIB_USE_EXTRINSIC_GUESS: then the given R, T are the start), then each board pose by cv::solvePnP
   in camera 1.
2. One joint bundle adjustment (cv::LMSolver, analytic Jacobians) of the reprojection error in both images over
   both cameras' intrinsics and distortion (as `flags` allow), R, T and every board pose.
3. Outliers: a corner observation whose residual exceeds outlierThreshold * s (s the residual sigma) is left
   out, and step 2 is repeated, until none is left (at most 5 rounds). outlierThreshold <= 0 keeps them all.
4. Sigma_k (see #CalibrationCovarianceMethod), sigma_p (StereoRigCalibration::imagePointSigma) and the
   per-view diagnostics.

The bundle adjustment minimizes exactly what cv::stereoCalibrate minimizes (same model, same parameters, same
flags) and converges further (criteria). With CALIB_SAME_FOCAL_LENGTH the results differ: OpenCV 4.6 copies
camera 1's focal lengths into camera 2 at every step but optimizes them with camera 1's residuals only, so it
stops above the minimum of the tied problem, which this function reaches.

@param objectPoints per view, the target's points in its own frame (vector<vector<Point3f>> or a vector of
Nx3 / Nx1 3-channel arrays), in the length unit of the result. The views must use the same points in the same
order (a full chessboard).
@param imagePoints1 per view, the points' projections in camera 1, px (vector<vector<Point2f>> or equivalent).
@param imagePoints2 per view, in camera 2.
@param cameraMatrix1 in/out 3x3 camera matrix of camera 1 [fx 0 cx; 0 fy cy; 0 0 1] (input used with
CALIB_USE_INTRINSIC_GUESS, CALIB_FIX_INTRINSIC, CALIB_FIX_ASPECT_RATIO, CALIB_FIX_PRINCIPAL_POINT,
CALIB_FIX_FOCAL_LENGTH, as in cv::calibrateCamera).
@param distCoeffs1 in/out distortion of camera 1 (OpenCV's order; 5 coefficients, 8 with CALIB_RATIONAL_MODEL,
12 with CALIB_THIN_PRISM_MODEL, 14 with CALIB_TILTED_MODEL, or the input's length if longer). Written 1 x n.
@param cameraMatrix2 in/out camera matrix of camera 2.
@param distCoeffs2 in/out distortion of camera 2.
@param imageSize size of both images, px.
@param R in/out 3x3 rotation from camera-1 to camera-2 coordinates (input with CALIB_USE_EXTRINSIC_GUESS).
@param T in/out 3x1 translation: x2 = R x1 + T, in objectPoints' unit.
@param flags cv::CALIB_* flags, with cv::stereoCalibrate's meaning: CALIB_FIX_INTRINSIC,
CALIB_USE_INTRINSIC_GUESS, CALIB_USE_EXTRINSIC_GUESS, CALIB_FIX_PRINCIPAL_POINT, CALIB_FIX_FOCAL_LENGTH,
CALIB_FIX_ASPECT_RATIO, CALIB_SAME_FOCAL_LENGTH (both cameras share fx and fy), CALIB_ZERO_TANGENT_DIST, CALIB_FIX_TANGENT_DIST,
CALIB_FIX_K1 ... CALIB_FIX_K6, CALIB_RATIONAL_MODEL, CALIB_THIN_PRISM_MODEL, CALIB_FIX_S1_S2_S3_S4,
CALIB_TILTED_MODEL, CALIB_FIX_TAUX_TAUY. Other bits are rejected.
@param criteria termination of the bundle adjustment: maximum iterations, and the step (in units of each
parameter's scale) below which it stops.
@param covarianceMethod a #CalibrationCovarianceMethod.
@param outlierThreshold residual threshold of step 3, in units of s (default 4), or <= 0 for none.
@return the result (the rig, Sigma_k, sigma_p, diagnostics).
@throws cv::Exception (StsBadArg / StsBadSize) naming the argument: fewer than 3 views, views of different
sizes, fewer than 4 points per view, images of another size than imageSize, non-finite values, unsupported
flags; (StsNoConv) when the bundle adjustment's normal matrix is singular (the views do not determine the
parameters).
@sa cv::stereoCalibrate, cv::calibrateCameraExtended, detectChessboardCorners, PinholeRigModel, writeCalibration
 */
CV_EXPORTS_W StereoRigCalibration calibrateStereoRig(
    InputArrayOfArrays objectPoints, InputArrayOfArrays imagePoints1, InputArrayOfArrays imagePoints2,
    InputOutputArray cameraMatrix1, InputOutputArray distCoeffs1,
    InputOutputArray cameraMatrix2, InputOutputArray distCoeffs2,
    Size imageSize, InputOutputArray R, InputOutputArray T, int flags = 0,
    TermCriteria criteria = TermCriteria(TermCriteria::COUNT + TermCriteria::EPS, 200, 1e-10),
    int covarianceMethod = CALIB_COVARIANCE_AUTO, double outlierThreshold = 4.0);

/** @brief The residuals of calibrateStereoRig()'s bundle adjustment and their analytic Jacobian with respect to
the rig's whole parameter vector k and every board pose.

@param rig a two-view rig (world frame = camera 1's frame).
@param objectPoints per view, the board's points in the board frame (as calibrateStereoRig()); every view must
have the same number n of points.
@param imagePoints1 per view, their images in camera 1, px.
@param imagePoints2 per view, in camera 2.
@param rvecs per view, the rotation vector of the board pose in camera 1 (x_cam1 = R(rvec) X_board + tvec).
@param tvecs per view, its translation.
@param residuals output 4nN x 1 CV_64F: per view, camera 1's corners (u - u_observed, v - v_observed) in order,
then camera 2's, px.
@param jacobian optional output 4nN x (numParams() + 6N) CV_64F: d(residuals)/d(k, rvec_0, tvec_0, rvec_1, ...),
k in the rig's paramNames() order.
@throws cv::Exception naming the argument for mismatched sizes or a non-finite entry, or (StsBadArg) when a board
point is behind a camera.
 */
CV_EXPORTS void computeStereoReprojectionResiduals(const Ptr<PinholeRigModel>& rig, InputArrayOfArrays objectPoints,
                                                     InputArrayOfArrays imagePoints1, InputArrayOfArrays imagePoints2,
                                                     const std::vector<Vec3d>& rvecs, const std::vector<Vec3d>& tvecs,
                                                     OutputArray residuals, OutputArray jacobian = noArray());

/** @brief Finds the inner corners of a chessboard with sub-pixel accuracy, with a refinement window sized to the
board's corner spacing in this image.

cv::findChessboardCorners (CALIB_CB_ADAPTIVE_THRESH + CALIB_CB_NORMALIZE_IMAGE, plus `flags`), then
cv::cornerSubPix with the half-window \f$w = \lfloor 0.35\, d_{min} \rfloor\f$ clamped to [2, 11] px, d_min the
smallest distance between neighbouring corners of the detected board. A fixed (11, 11) half-window, as often
used, reaches into the neighbouring squares on small or foreshortened boards and pulls the corners there.
@param image 8-bit grey or colour image.
@param patternSize inner corners per row and per column (cv::findChessboardCorners' patternSize).
@param corners output corners, row-major on the board, vector<Point2f> (or Nx1 CV_32FC2), px.
@param flags extra cv::CALIB_CB_* flags.
@return whether the whole board was found (corners is empty otherwise).
 */
CV_EXPORTS_W bool detectChessboardCorners(InputArray image, Size patternSize, OutputArray corners, int flags = 0);

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_CALIBRATION_HPP
