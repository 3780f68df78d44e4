// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_MODELS_HPP
#define OPENCV_STEREO_UNCERTAINTY_MODELS_HPP

#include <vector>

#include "opencv2/core.hpp"

namespace cv {
namespace stereo_uncertainty {

//! @addtogroup stereo_uncertainty_models
//! @{

/** @brief Outcome of a per-point operation (projection, back-projection, triangulation).

Data-dependent failures are reported with these values and never thrown. Unless a value says
otherwise, the numeric outputs that go with a failed point are left unspecified (batch calls set
them to NaN) and must not be used.
 */
enum Status
{
    STATUS_OK = 0,                        //!< the outputs are valid
    STATUS_BEHIND_VIEW = 1,               //!< the point lies at or behind a view's projection centre
    STATUS_OUTSIDE_IMAGE = 2,             //!< the pixel was computed and is valid, but lies outside the view's image
    STATUS_NO_CONVERGENCE = 3,            //!< an iteration (undistortion, ray aiming, Levenberg-Marquardt) did not converge
    STATUS_TOTAL_INTERNAL_REFLECTION = 4, //!< the ray is totally internally reflected at a refracting surface
    STATUS_MISSED_SURFACE = 5,            //!< the ray misses a refracting surface (parallel to it, or the surface is behind it)
    STATUS_WRONG_CHANNEL = 6,             //!< the pixel does not belong to the requested view (prism: other half of the sensor)
    STATUS_PARALLEL_RAYS = 7,             //!< the views' rays are (nearly) parallel: the point is not determined
    STATUS_INVALID_INPUT = 8              //!< an input value of this point is not finite
};

/** @brief Short lower-case name of a #Status value ("ok", "behind_view", "outside_image", "no_convergence",
"total_internal_reflection", "missed_surface", "wrong_channel", "parallel_rays", "invalid_input"), used in the
tool's outputs. Unknown values give "unknown".
 */
CV_EXPORTS_W String statusName(int status);

/** @brief A ray (line of sight) in the world frame: the points c + s*v, s >= 0.

c is a point on the ray (mm, world frame): the projection centre for a pinhole view, the exit point on
the last refracting surface for a prism view. v is the unit direction (world frame) pointing into the scene.
 */
struct CV_EXPORTS_W_SIMPLE Ray
{
    CV_WRAP Ray() : c(0, 0, 0), v(0, 0, 1) {}
    Ray(const Vec3d& c_, const Vec3d& v_) : c(c_), v(v_) {}
    CV_PROP_RW Vec3d c;  //!< a point on the ray, world frame, mm
    CV_PROP_RW Vec3d v;  //!< unit direction, world frame
};

/** @brief An image formation model of N views: the forward map (world point -> image point of view i) and
the inverse map (image point of view i -> world ray), their Jacobians, and the calibration parameter vector k.

This is the interface of section 1 of @cite Gorevoy2018: every triangulation and error propagation algorithm
of the module takes any model implementing it. Both maps exist for every model; hasExplicitForward() tells
which one is closed-form (pinhole: forward; prism: inverse), which selects the default triangulation cost.

The parameter vector k gathers every calibrated quantity of the model in one flat CV_64F vector whose order
is given by paramNames() and documented by each model. A calibration covariance (Sigma_k) refers to that
order, and error propagation perturbs the model through withParams().

**Thread safety.** Models are immutable after construction (read() excepted): all const methods may be
called concurrently.

**Implementing a model.** Override the pure virtual functions. projectPoint() and backprojectPoint() are
the allocation-free core used in hot loops; the batch functions project() and backproject() are built on
them.
 */
class CV_EXPORTS_W ImageFormationModel : public Algorithm
{
public:
    //! Number of views N (>= 2 for a stereoscopic system).
    CV_WRAP virtual int numViews() const = 0;

    //! Size of the image the view's pixels belong to (px). For a prism model both views share one sensor.
    CV_WRAP virtual Size imageSize(int view) const = 0;

    /** @brief Whether an image point belongs to the view's image: inside the sensor
    ([-0.5, width-0.5] x [-0.5, height-0.5]) and, for a prism model, on the view's side of the split.
     */
    CV_WRAP virtual bool isInImage(int view, const Point2d& imagePoint) const = 0;

    /** @brief True when the forward map (projectPoint) is closed-form and the inverse map iterative
    (pinhole), false for the converse (prism ray tracing). Selects the default triangulation cost.
     */
    CV_WRAP virtual bool hasExplicitForward() const = 0;

    //! Length of the calibration parameter vector k.
    CV_WRAP virtual int numParams() const = 0;

    //! Names of the entries of k, in order (e.g. "view0.fx"). The order is the one Sigma_k refers to.
    CV_WRAP virtual std::vector<String> paramNames() const = 0;

    //! The calibration parameter vector k, numParams() x 1, CV_64F.
    CV_WRAP virtual void getParams(OutputArray params) const = 0;

    /** @brief A new model equal to this one except that its parameter vector is k.
    @param params numParams() values (any 1-channel shape, converted to double), in paramNames() order.
    @throws cv::Exception (StsBadArg) naming the offending entry when k is not a valid model (wrong
    length, non-finite value, non-positive focal length, ...).
     */
    CV_WRAP virtual Ptr<ImageFormationModel> withParams(InputArray params) const = 0;

    /** @brief Forward map of one point: world point -> image point of a view (the core, allocation-free).

    @param view zero-based view index.
    @param worldPoint world frame, mm.
    @param imagePoint output pixel (u, v), px. Valid when the status is STATUS_OK even when the pixel lies
    outside the image (use isInImage()).
    @param dPoint if not null, receives d(u,v)/d(worldPoint), 2x3.
    @param dParams if not null, receives d(u,v)/dk, 2 x numParams() row-major (dParams[r*numParams()+j]).
    @return a #Status: STATUS_OK, or the reason there is no image point (STATUS_BEHIND_VIEW,
    STATUS_NO_CONVERGENCE, STATUS_WRONG_CHANNEL, ...). Never throws for data-dependent failures.
     */
    virtual int projectPoint(int view, const Vec3d& worldPoint, Vec2d& imagePoint,
                             Matx23d* dPoint = 0, double* dParams = 0) const = 0;

    /** @brief Inverse map of one image point: pixel of a view -> world ray (the core, allocation-free).

    @param view zero-based view index.
    @param imagePoint pixel (u, v), px.
    @param ray output ray (c, unit v), world frame.
    @param dImage if not null, receives d(c, v)/d(u, v), 6x2 (rows cx, cy, cz, vx, vy, vz).
    @param dParams if not null, receives d(c, v)/dk, 6 x numParams() row-major.
    @return a #Status (STATUS_OK, STATUS_NO_CONVERGENCE, STATUS_TOTAL_INTERNAL_REFLECTION,
    STATUS_MISSED_SURFACE, STATUS_WRONG_CHANNEL, ...).
     */
    virtual int backprojectPoint(int view, const Vec2d& imagePoint, Ray& ray,
                                 Matx<double, 6, 2>* dImage = 0, double* dParams = 0) const = 0;

    /** @brief Batch forward map of many points into one view.

    @param view zero-based view index.
    @param worldPoints Nx3 1-channel or Nx1/1xN 3-channel array, or vector<Point3d>/vector<Point3f>; world frame, mm.
    @param imagePoints output Nx2 CV_64F, px (NaN where the status is not STATUS_OK).
    @param status optional output Nx1 CV_32S #Status per point; STATUS_OUTSIDE_IMAGE marks valid pixels
    that fall outside the view's image.
    @param dPoint optional output 2N x 3 CV_64F: rows 2i, 2i+1 are d(u_i, v_i)/d(worldPoint_i).
    @param dParams optional output 2N x numParams() CV_64F: d(u_i, v_i)/dk.
     */
    CV_WRAP void project(int view, InputArray worldPoints, OutputArray imagePoints,
                         OutputArray status = noArray(), OutputArray dPoint = noArray(),
                         OutputArray dParams = noArray()) const;

    /** @brief Batch inverse map of many image points of one view.

    @param view zero-based view index.
    @param imagePoints Nx2 1-channel or Nx1/1xN 2-channel array, or vector<Point2d>/vector<Point2f>; px.
    @param rayOrigins output Nx3 CV_64F, the points c (world frame, mm; NaN where not STATUS_OK).
    @param rayDirections output Nx3 CV_64F, the unit directions v (world frame).
    @param status optional output Nx1 CV_32S #Status per point.
    @param dImage optional output 6N x 2 CV_64F: rows 6i..6i+5 are d(c_i, v_i)/d(u_i, v_i).
    @param dParams optional output 6N x numParams() CV_64F: d(c_i, v_i)/dk.
     */
    CV_WRAP void backproject(int view, InputArray imagePoints, OutputArray rayOrigins,
                             OutputArray rayDirections, OutputArray status = noArray(),
                             OutputArray dImage = noArray(), OutputArray dParams = noArray()) const;
};

/** @brief N-view rig of pinhole cameras with OpenCV's distortion model, eq. (1) of @cite Gorevoy2018.

View i maps a world point X (mm) to the camera frame x = R_i X + t_i (viewFromWorld), projects it
centrally to (x/z, y/z), distorts it with OpenCV's model (the same as cv::projectPoints: radial k1..k6,
tangential p1 p2, thin prism s1..s4, tilt taux tauy) and applies the camera matrix
[fx skew cx; 0 fy cy; 0 0 1]. With skew = 0 projectPoint() equals cv::projectPoints (which ignores the
skew entry of the camera matrix). The inverse map undoes the camera matrix, inverts the distortion by
Newton's method to convergence (a pixel that does not converge gets STATUS_NO_CONVERGENCE) and returns the
ray from the projection centre -R_i^T t_i.

**Parameter vector k.** View-major; for view i a block of 5 + n_i + 6 values, n_i its number of
distortion coefficients (4, 5, 8, 12 or 14):
`view<i>.fx, .fy, .cx, .cy, .skew` (px), then the distortion coefficients in OpenCV's order
`.k1 .k2 .p1 .p2 [.k3 [.k4 .k5 .k6 [.s1 .s2 .s3 .s4 [.taux .tauy]]]]`, then the rotation vector of R_i
`.rx .ry .rz` (rad, cv::Rodrigues) and `.tx .ty .tz` (mm). For a rig from cv::stereoCalibrate the pose of
view 0 is the identity and stays so unless Sigma_k says otherwise.
 */
class CV_EXPORTS_W PinholeRigModel : public ImageFormationModel
{
public:
    /** @brief A two-camera rig from cv::stereoCalibrate's outputs, in its argument order and meaning.

    The world frame is camera 1's frame (view 0).
    @param cameraMatrix1 3x3 camera matrix of camera 1 (view 0), px; A(0,1) is the skew.
    @param distCoeffs1 distortion of camera 1: 4, 5, 8, 12 or 14 coefficients (row or column), or empty for none.
    @param cameraMatrix2 3x3 camera matrix of camera 2 (view 1).
    @param distCoeffs2 distortion of camera 2.
    @param imageSize size of both images, px.
    @param R 3x3 rotation (or 3x1 rotation vector) from camera-1 coordinates to camera-2 coordinates.
    @param T 3x1 translation, mm: x2 = R x1 + T.
    @throws cv::Exception naming the argument when a shape is wrong, R is not a rotation to 1e-6, or a
    focal length is not positive.
     */
    CV_WRAP static Ptr<PinholeRigModel> create(InputArray cameraMatrix1, InputArray distCoeffs1,
                                               InputArray cameraMatrix2, InputArray distCoeffs2,
                                               const Size& imageSize, InputArray R, InputArray T);

    /** @brief An N-view rig (N >= 1; triangulation needs N >= 2).
    @param cameraMatrices N 3x3 camera matrices, px.
    @param distCoeffs N distortion vectors (4, 5, 8, 12 or 14 coefficients, or empty).
    @param imageSizes N image sizes, px.
    @param rvecs N rotation vectors (3x1) or matrices (3x3) of R_i, world -> view i.
    @param tvecs N translations t_i (3x1, mm): x_i = R_i X + t_i.
     */
    CV_WRAP static Ptr<PinholeRigModel> createMultiView(InputArrayOfArrays cameraMatrices,
                                                        InputArrayOfArrays distCoeffs,
                                                        const std::vector<Size>& imageSizes,
                                                        InputArrayOfArrays rvecs, InputArrayOfArrays tvecs);

    //! An empty rig (no views), to be filled by read().
    CV_WRAP static Ptr<PinholeRigModel> create();

    //! Camera matrix of a view, 3x3 CV_64F.
    CV_WRAP virtual Mat cameraMatrix(int view) const = 0;
    //! Distortion coefficients of a view, 1 x n CV_64F (n = 0, 4, 5, 8, 12 or 14).
    CV_WRAP virtual Mat distCoeffs(int view) const = 0;
    //! Pose of a view: x_view = R X_world + t; R 3x3 CV_64F, t 3x1 CV_64F (mm).
    CV_WRAP virtual void getPose(int view, OutputArray R, OutputArray t) const = 0;
};

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_MODELS_HPP
