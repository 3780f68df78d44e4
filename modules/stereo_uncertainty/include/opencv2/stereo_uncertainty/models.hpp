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
    STATUS_INVALID_INPUT = 8,             //!< an input value of this point is not finite
    STATUS_DISTORTION_FOLD = 9,           //!< the point lies where the view's lens distortion folds over (is not one-to-one)
    /** an estimated variance came out negative: the unscented transform with a negative centre weight
    (lambda < 0, e.g. kappa < 0 with alpha = 1) gives a covariance that is not positive semi-definite, and the
    measurement's sigma (or a point sampling of its points) is then not defined. Reported instead of clamping the
    variance to 0 (a silent sigma of 0). */
    STATUS_NEGATIVE_VARIANCE = 10,
    STATUS_INVALID_CALIBRATION = 11,      //!< a drawn (or bias-shifted) calibration k is not a valid model (e.g. a focal length <= 0)
    STATUS_ILL_CONDITIONED = 12           //!< linearization: the normal matrix H of the triangulation is (numerically) singular
};

/** @brief Short lower-case name of a #Status value ("ok", "behind_view", "outside_image", "no_convergence",
"total_internal_reflection", "missed_surface", "wrong_channel", "parallel_rays", "invalid_input",
"distortion_fold", "negative_variance", "invalid_calibration", "ill_conditioned"), used in the
tool's outputs. Unknown values give "unknown".
 */
CV_EXPORTS_W String statusName(int status);

/** @brief A ray (line of sight) in the world frame: the points c + s*v, s >= 0.

c is a point on the ray (mm, world frame): the projection centre for a pinhole view, the exit point on
the last refracting surface for a prism view. v is the unit direction (world frame) pointing into the scene.
 */
struct CV_EXPORTS_W_SIMPLE Ray
{
    //! The optical axis: c = (0, 0, 0), v = (0, 0, 1).
    CV_WRAP Ray() : c(0, 0, 0), v(0, 0, 1) {}
    //! The ray from c_ (mm, world frame) along v_ (unit, world frame; not normalized here).
    Ray(const Vec3d& c_, const Vec3d& v_) : c(c_), v(v_) {}
    CV_PROP_RW Vec3d c;  //!< a point on the ray, world frame, mm
    CV_PROP_RW Vec3d v;  //!< unit direction, world frame
};

/** @brief An image formation model of N views: the forward map (world point -> image point of view i) and
the inverse map (image point of view i -> world ray), their Jacobians, and the calibration parameter vector k.

This is the interface of section 1 of @cite Gorevoy2018. Every triangulation and error propagation algorithm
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
    @param worldPoints Nx3 1-channel or Nx1/1xN 3-channel array, or `vector<Point3d>`/`vector<Point3f>`; world frame, mm.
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
    @param imagePoints Nx2 1-channel or Nx1/1xN 2-channel array, or `vector<Point2d>`/`vector<Point2f>`; px.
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

**Forward map** of view i (exactly cv::projectPoints, OpenCV 4.x formula order):
1. camera frame: \f$(x_c, y_c, z_c) = R_i X + t_i\f$ (viewFromWorld; X world frame, mm). A point with
   \f$z_c \le 0\f$ (at or behind the plane of the projection centre, or so close to it that \f$x_c/z_c\f$
   overflows) gives STATUS_BEHIND_VIEW, and no pixel;
2. central projection \f$x = x_c/z_c,\ y = y_c/z_c\f$, \f$r^2 = x^2 + y^2\f$;
3. distortion: \f$x'' = x\frac{1 + k_1 r^2 + k_2 r^4 + k_3 r^6}{1 + k_4 r^2 + k_5 r^4 + k_6 r^6}
   + 2p_1xy + p_2(r^2 + 2x^2) + s_1r^2 + s_2r^4\f$,
   \f$y'' = y\frac{\dots}{\dots} + p_1(r^2 + 2y^2) + 2p_2xy + s_3r^2 + s_4r^4\f$;
4. tilted sensor: \f$(x_d, y_d, 1) \propto T(\tau_x, \tau_y)\,(x'', y'', 1)^T\f$ with OpenCV's tilt matrix
   (calib3d's CALIB_TILTED_MODEL; identity when \f$\tau_x = \tau_y = 0\f$);
5. pixels: \f$u = f_x x_d + s\,y_d + c_x,\ v = f_y y_d + c_y\f$, s the skew A(0,1). cv::projectPoints ignores
   the skew, so the two agree (to rounding) when s = 0.

Missing trailing coefficients are zero (a 5-coefficient vector is k1 k2 p1 p2 k3).

**Distortion fold-over.** A strong distortion, or any rational one (a 14-coefficient vector from
`CALIB_RATIONAL_MODEL`, as OpenCV's stereo_calib.cpp writes), is one-to-one only near the image centre:
beyond some angle the distorted radius \f$r_d(r) = r\,\frac{1 + k_1 r^2 + k_2 r^4 + k_3 r^6}{1 + k_4 r^2 +
k_5 r^4 + k_6 r^6}\f$ stops growing (its first maximum) or the denominator vanishes (a pole), and points farther
out are imaged back onto pixels that belong to other directions: plausible pixels that are wrong. Each view
computes once, from its coefficients, the fold radius r* (distortionFoldRadius(): the first root of the
denominator or of \f$dr_d/dr\f$). Every point beyond it gets STATUS_DISTORTION_FOLD in both directions:
projectPoint() of a world point with \f$x^2 + y^2 \ge r^{*2}\f$, backprojectPoint() of a pixel beyond
\f$r_d(r^*)\f$ or whose undistortion lands beyond r*. The tangential (p1, p2) and thin-prism (s1..s4) terms are
not radially symmetric: for them the determinant of the 2x2 Jacobian of the whole distortion is checked at the
point itself (it must be positive: the map keeps its orientation there), in both directions, and so it is for a
radial distortion that can fold at all (a guard against a fold narrower than the 0.25 deg grid of incidence
angles on which r* is bracketed before it is bisected); the tilt is
checked for a positive homogeneous coordinate (the homography does not map the point through infinity).
Everything built on the two maps (Jacobians, triangulation, error propagation) inherits the status.

**Inverse map** (backprojectPoint): undo the camera matrix (and skew), undo the tilt (an exact homography),
then invert the distortion by Newton's method with its analytic 2x2 Jacobian, started at the distorted point.
The iteration is kept inside the fold radius r* (a step that leaves the disc is halved). The solution is
accepted when its residual is below 1e-11 px (or a few ulps of the normalized coordinates, if larger), it lies
inside r*, the distortion Jacobian has a positive determinant there and the radial factor is positive (the
branch of the distortion that contains the image centre); a solution that violates one of the three
conditions, or a pixel beyond \f$r_d(r^*)\f$, gives STATUS_DISTORTION_FOLD; an iteration that oscillates or
diverges gives STATUS_NO_CONVERGENCE. Never a wrong ray. The ray is \f$c = -R_i^T t_i\f$ (the projection centre, world
frame, mm), \f$v = \mathrm{normalize}(R_i^T (x_u, y_u, 1)^T)\f$.

**Jacobians.** All analytic. projectPoint: d(u,v)/dX (2x3) and d(u,v)/dk (2 x numParams(), zero outside
the block of the view). backprojectPoint: d(c,v)/d(u,v) (6x2; the rows of c are zero) and d(c,v)/dk
(6 x numParams()), through the implicit function theorem at the converged undistorted point.

**Parameter vector k.** View-major; view i owns the block of 5 + n_i + 6 values starting at paramOffset(i),
n_i its number of distortion coefficients (0 when the view has none, else 4, 5, 8, 12 or 14):
`view<i>.fx, .fy, .cx, .cy, .skew` (px), then the distortion coefficients in OpenCV's order
`.k1 .k2 .p1 .p2 [.k3 [.k4 .k5 .k6 [.s1 .s2 .s3 .s4 [.taux .tauy]]]]` (dimensionless; tau in rad), then the
rotation vector of R_i `.rx .ry .rz` (rad, cv::Rodrigues) and `.tx .ty .tz` (mm). For a rig from
cv::stereoCalibrate the pose of view 0 is the identity and stays so unless Sigma_k says otherwise.
A rotation given as a 3x3 matrix is stored as its rotation vector (cv::Rodrigues) and turned back into a
matrix, so that the model equals withParams(getParams()) exactly.

**Image.** isInImage(): u in [-0.5, width-0.5] and v in [-0.5, height-0.5]; a view whose image size is 0x0
(unknown) accepts every finite pixel.

**File format** (Algorithm::write() / read(); read() reads the node it is given, e.g. the file root, and
throws naming the offending node, e.g. "views[1].camera_matrix must be a 3x3 CV_64F matrix, got 2x3"):
@code{.yaml}
model: "pinhole_rig"
views:                       # one map per view, in view order
  - image_width: 1600        # px (0 with image_height 0: unknown)
    image_height: 1200
    camera_matrix: !!opencv-matrix           # 3x3 [fx skew cx; 0 fy cy; 0 0 1], px
    distortion_coefficients: !!opencv-matrix # 1xn, n in {0,4,5,8,12,14}; may be absent (none)
    rotation: !!opencv-matrix                # 3x3 R_i (world -> view), or instead
    # rotation_vector: !!opencv-matrix       # 3x1 rotation vector of R_i, rad
    translation: !!opencv-matrix             # 3x1 t_i, mm: x_i = R_i X + t_i
@endcode
write() emits `rotation`. Matrices may also be given as plain sequences of numbers (row-major).

**Thread safety.** Immutable after creation (read() excepted); all const methods may be called
concurrently. projectPoint() and backprojectPoint() do not allocate.
 */
class CV_EXPORTS_W PinholeRigModel : public ImageFormationModel
{
public:
    /** @brief A two-camera rig from cv::stereoCalibrate's outputs, in its argument order and meaning.

    The world frame is camera 1's frame (view 0, pose identity).
    @param cameraMatrix1 3x3 camera matrix of camera 1 (view 0), px, CV_64F or CV_32F: [fx s cx; 0 fy cy; 0 0 1]
    with fx, fy > 0; A(0,1) is the skew s.
    @param distCoeffs1 distortion of camera 1: 4, 5, 8, 12 or 14 coefficients (row or column), or empty for none.
    @param cameraMatrix2 3x3 camera matrix of camera 2 (view 1).
    @param distCoeffs2 distortion of camera 2.
    @param imageSize size of both images, px (Size() for unknown).
    @param R 3x3 rotation (or 3x1 rotation vector) from camera-1 coordinates to camera-2 coordinates.
    @param T 3x1 translation, mm: x2 = R x1 + T.
    @throws cv::Exception naming the argument when a shape is wrong, a value is not finite, R is not a rotation
    to 1e-6 (|R^T R - I| and det R), a focal length is not positive or the distortion length is invalid.
     */
    CV_WRAP static Ptr<PinholeRigModel> create(InputArray cameraMatrix1, InputArray distCoeffs1,
                                               InputArray cameraMatrix2, InputArray distCoeffs2,
                                               const Size& imageSize, InputArray R, InputArray T);

    /** @brief An N-view rig (N >= 1; triangulation needs N >= 2).
    @param cameraMatrices N 3x3 camera matrices, px (`vector<Mat>` or `vector<Matx33d>`).
    @param distCoeffs N distortion vectors (4, 5, 8, 12 or 14 coefficients, or empty), or an empty list for no
    distortion in any view.
    @param imageSizes N image sizes, px, or an empty vector for unknown sizes.
    @param rvecs N rotation vectors (3x1) or matrices (3x3) of R_i, world -> view i.
    @param tvecs N translations t_i (3x1, mm): x_i = R_i X + t_i.
    @throws cv::Exception naming the entry (e.g. "rvecs[1]") as for create().
     */
    CV_WRAP static Ptr<PinholeRigModel> createMultiView(InputArrayOfArrays cameraMatrices,
                                                        InputArrayOfArrays distCoeffs,
                                                        const std::vector<Size>& imageSizes,
                                                        InputArrayOfArrays rvecs, InputArrayOfArrays tvecs);

    //! An empty rig (no views), to be filled by read().
    CV_WRAP static Ptr<PinholeRigModel> create();

    //! Camera matrix of a view, 3x3 CV_64F [fx skew cx; 0 fy cy; 0 0 1], px.
    CV_WRAP virtual Mat cameraMatrix(int view) const = 0;
    //! Distortion coefficients of a view, 1 x n CV_64F (n = 4, 5, 8, 12 or 14), or an empty Mat for none.
    CV_WRAP virtual Mat distCoeffs(int view) const = 0;
    //! Pose of a view: x_view = R X_world + t; R 3x3 CV_64F, t 3x1 CV_64F (mm).
    CV_WRAP virtual void getPose(int view, OutputArray R, OutputArray t) const = 0;
    //! Index in k of the first parameter of a view (its fx); the view's block has 11 + n_i entries.
    CV_WRAP virtual int paramOffset(int view) const = 0;

    /** @brief The fold radius r* of a view's radial distortion: the undistorted radius
    \f$r = \sqrt{x^2 + y^2}\f$ (normalized coordinates x = x_c/z_c, y = y_c/z_c of the camera frame, i.e.
    the tangent of the angle from the optical axis) up to which the radial distortion is one-to-one; +inf when
    it never folds (no distortion, or a monotonic one up to 89.75 deg off axis). See "Distortion fold-over"
    above. Computed once per view from the coefficients.
     */
    CV_WRAP virtual double distortionFoldRadius(int view) const = 0;
};

/** @brief The single-sensor stereo prism endoscope: a non-central ray-tracing model, eq. (2) of
@cite Gorevoy2018.

One lens and one sensor look through a biprism; the image is split at the column u_split: view 0
(channel 1 of the paper) is the half u < u_split, view 1 (channel 2) the half u >= u_split. Both views share
the camera (intrinsics and distortion), the glass and the rigid transform E; each view has its own two
refracting planes (plane 1 = the back face the light from the lens enters, plane 2 = the front face it
leaves by). A plane is \f$\{x : n \cdot x = d\}\f$ in the lens frame, n a unit normal, d in mm.

**Inverse map** (backprojectPoint, closed form) of a pixel p = (u, v) of view i, exactly the chain of
the project's specification (lens frame = camera frame: x right, y down, z along the optical axis, origin
at the projection centre):
1. \f$y_d = (v - c_y)/f_y,\ x_d = (u - c_x - s\,y_d)/f_x\f$ (s the skew; the pixel origin is the centre of
   the top-left pixel);
2. explicit inverse radial distortion: \f$r^2 = x_d^2 + y_d^2,\ (x_u, y_u) = (x_d, y_d)(1 + k_1 r^2 + k_2 r^4)\f$;
3. the ray from (0,0,0) with unit direction \f$\mathrm{normalize}(x_u, y_u, 1)\f$;
4. intersection with plane 1 of view i and refraction from air (index 1) into the glass (index n_g);
5. intersection with plane 2 of view i and refraction from the glass into air;
6. \f$E^{-1}\f$: \f$c = R^T(c_L - t),\ v = R^T v_L\f$ with (R, t) = lensFromWorld (x_lens = R x_world + t).

Refraction is the vector Snell law: for a unit incoming direction i and the plane normal n oriented so
that \f$n \cdot i < 0\f$, \f$\eta = n_{from}/n_{to}\f$, \f$k = 1 - \eta^2(1 - (n \cdot i)^2)\f$; k <= 0 is total
internal reflection (STATUS_TOTAL_INTERNAL_REFLECTION), otherwise
\f$t = \eta i - (\eta (n \cdot i) + \sqrt{k})\, n\f$. A ray parallel to a plane (\f$|n \cdot v| < 10^{-12}\f$) or whose
intersection lies at or behind its start misses it (STATUS_MISSED_SURFACE). The result is the world ray
(c, v): c the exit point on plane 2 (mm), v the unit exit direction.

backprojectPoint() returns STATUS_WRONG_CHANNEL for a pixel on the other side of the split (view 0:
u >= u_split; view 1: u < u_split). A pixel on the view's side but outside the sensor is still traced
(STATUS_OK; isInImage() is false there), like an undistortion outside the image of a pinhole model.

**Forward map** (projectPoint, iterative: hasExplicitForward() is false) by ray aiming: Gauss-Newton
(with step halving) on the pixel p until the ray of p passes through the point x, the residual being the
two components of \f$b = (I - v v^T)(c - x)\f$ in a basis perpendicular to v. It starts from the view's
virtual pinhole (the least-squares centre of the view's rays, precomputed at construction, with a cubic
map from ray direction to pixel fitted on a grid of the view's pixels) and stops when the Newton step is
below 1e-10 px, accepting only a residual below 1e-9 mm. It returns STATUS_OK with the pixel (which may
lie outside the sensor: see isInImage()), or:
- STATUS_BEHIND_VIEW when the point is not on the scene side of the view's plane 2 (every ray of the view
  leaves into that half-space: a point behind the lens, between the lens and the prism, inside the prism or
  behind the extended face is never seen), not in front of the view's virtual centre, or before the exit
  point c along the converged ray;
- STATUS_WRONG_CHANNEL when the pixel whose ray passes through the point is on the other side of the split
  (the point is seen, if at all, by the other view only). A pixel within 1e-9 px of the split (the
  iteration's precision) counts as the view's and is returned on its side;
- STATUS_TOTAL_INTERNAL_REFLECTION (STATUS_MISSED_SURFACE) when the iteration is stopped at the edge of
  the totally reflected region (of the region whose rays miss a plane, e.g. rays that would leave the glass
  past the prism's edge, far outside the field): the point could only be seen through it, no pixel of the
  view images it;
- STATUS_NO_CONVERGENCE otherwise (e.g. far outside the field). No wrong pixel is ever returned.

**Jacobians**, all analytic: backprojectPoint gives d(c,v)/d(u,v) (6x2) and d(c,v)/dk (6 x 26; the
columns of the other view's planes are zero) by the chain rule through the six steps. projectPoint gives
d(u,v)/dX (2x3) and d(u,v)/dk (2 x 26) by the implicit function theorem applied to b(p, X, k) = 0 with the
backprojection Jacobians at the converged pixel: with B a 3x2 basis perpendicular to v and s = v.(X - c),
\f$J = B^T(\partial c/\partial p + s\,\partial v/\partial p)\f$, \f$\partial p/\partial X = J^{-1}B^T\f$,
\f$\partial p/\partial k = -J^{-1}B^T(\partial c/\partial k + s\,\partial v/\partial k)\f$.

**Parameter vector k** (numParams() = 26), in this order (paramNames() in quotes):
| index | name | unit | meaning |
| --- | --- | --- | --- |
| 0-4 | "fx" "fy" "cx" "cy" "skew" | px | camera matrix [fx skew cx; 0 fy cy; 0 0 1] |
| 5-6 | "k1" "k2" | - | inverse radial distortion of step 2 |
| 7 | "n_g" | - | refractive index of the glass |
| 8-10 | "plane1.view0.angle_x" "plane1.view0.angle_y" "plane1.view0.d" | rad, rad, mm | plane 1 of view 0 |
| 11-13 | "plane1.view1.angle_x" ... | | plane 1 of view 1 |
| 14-16 | "plane2.view0.angle_x" ... | | plane 2 of view 0 |
| 17-19 | "plane2.view1.angle_x" ... | | plane 2 of view 1 |
| 20-22 | "lensFromWorld.rx" ".ry" ".rz" | rad | rotation vector of R (cv::Rodrigues) |
| 23-25 | "lensFromWorld.tx" ".ty" ".tz" | mm | translation t: x_lens = R x_world + t |

Normal angles: \f$n = \mathrm{normalize}(\tan a_x, \tan a_y, 1)\f$, i.e. \f$a_x = \mathrm{atan}(n_x/n_z)\f$,
\f$a_y = \mathrm{atan}(n_y/n_z)\f$, both in (-pi/2, pi/2): the angle of the normal from the optical axis seen
in the xz plane and in the yz plane. The convention is regular for every normal with n_z > 0 (singular only
for planes parallel to the optical axis, which cannot be in the field), so also at the canonical normals
(a_x = 0 for plane 1, a_x = -38 deg / +38 deg for plane 2 of view 0 / view 1). Normals are stored with
n_z > 0 (a normal given with n_z < 0 is flipped together with d: the same plane). d is the offset along the
normal: the plane's intersection with the z axis is at z = d / n_z.

Plane 1 is one entry per view although the canonical endoscope (and most real prisms) has one back face
shared by both channels: the per-view form is the more general one (e.g. a back face that is a shallow roof
too), and a shared face is expressed in Sigma_k by fully correlated (equal) entries of the two blocks. The
split column u_split and the image size are not calibrated quantities and are not in k.

**Canonical endoscope** (the default Geometry): 1920x1080 px, fx = fy = 910, (cx, cy) = (960, 540),
skew 0, k1 = 0.05, k2 = 0, u_split = 960, n_g = 1.5168 (N-BK7), plane 1 of both views z = 0.8 mm, plane 2
through the ridge point (0, 0, 2.3) mm with n = normalize(-/+ tan 38 deg, 0, 1) for view 0 / view 1, E the
identity. Also available as builtinModel("paper-endoscope") and in samples/data/paper_endoscope.yml.

**File format** (Algorithm::write() / read(); read() reads the map it is given, e.g. the file root, and
throws naming the offending node, e.g. "prism model: node 'view1.plane2.normal' must be a sequence of 3
numbers"):
@code{.yaml}
model: "prism"
image_width: 1920            # px
image_height: 1080
u_split: 960.                # px, view 0: u < u_split
camera:
  fx: 910.                   # px
  fy: 910.
  cx: 960.
  cy: 540.
  skew: 0.                   # optional, default 0
  k1: 0.05                   # optional, default 0 (inverse radial distortion)
  k2: 0.                     # optional, default 0
glass_index: 1.5168
view0:
  plane1: { normal: [ 0., 0., 1. ], d: 0.8 }   # unit normal (lens frame), offset d (mm)
  plane2: { normal: [ -6.1566147532565818e-01, 0., 7.8801075360672201e-01 ], d: 1.8124247332954604e+00 }
view1:
  plane1: { normal: [ 0., 0., 1. ], d: 0.8 }
  plane2: { normal: [ 6.1566147532565818e-01, 0., 7.8801075360672201e-01 ], d: 1.8124247332954604e+00 }
lens_from_world:             # optional, default identity: x_lens = R x_world + t
  rvec: [ 0., 0., 0. ]       # rotation vector of R, rad
  tvec: [ 0., 0., 0. ]       # t, mm
@endcode

**Thread safety.** Immutable after creation (read() excepted); all const methods may be called
concurrently. projectPoint() and backprojectPoint() do not allocate.
 */
class CV_EXPORTS_W PrismModel : public ImageFormationModel
{
public:
    /** @brief Everything that defines a prism model. The default constructor gives the canonical endoscope.
    Frames: all vectors are in the lens frame (x right, y down, z along the optical axis, origin at the
    projection centre), except where a field says otherwise. Lengths in mm.
     */
    struct CV_EXPORTS_W_SIMPLE Geometry
    {
        //! The canonical endoscope (see PrismModel).
        CV_WRAP Geometry();
        //! Sensor size, px. Default 1920 x 1080.
        CV_PROP_RW Size imageSize;
        //! Focal length along u, px. Default 910.
        CV_PROP_RW double fx;
        //! Focal length along v, px. Default 910.
        CV_PROP_RW double fy;
        //! Principal point u, px. Default 960.
        CV_PROP_RW double cx;
        //! Principal point v, px. Default 540.
        CV_PROP_RW double cy;
        //! Skew, px (u = fx x_d + skew y_d + cx). Default 0.
        CV_PROP_RW double skew;
        //! Inverse radial distortion coefficient of r^2 (step 2 of the inverse map). Default 0.05.
        CV_PROP_RW double k1;
        //! Inverse radial distortion coefficient of r^4. Default 0.
        CV_PROP_RW double k2;
        //! Split column, px: view 0 is u < uSplit, view 1 is u >= uSplit. Default 960.
        CV_PROP_RW double uSplit;
        //! Refractive index of the prism glass (>= 1; air is 1). Default 1.5168 (N-BK7 at 587.6 nm).
        CV_PROP_RW double glassIndex;
        //! Unit normal of plane 1 (back face) of view 0, lens frame. Default (0, 0, 1).
        CV_PROP_RW Vec3d view0Plane1Normal;
        //! Offset d of plane 1 of view 0 (plane n.x = d), mm. Default 0.8.
        CV_PROP_RW double view0Plane1Offset;
        //! Unit normal of plane 2 (front face) of view 0, lens frame. Default normalize(-tan 38deg, 0, 1).
        CV_PROP_RW Vec3d view0Plane2Normal;
        //! Offset d of plane 2 of view 0, mm. Default 2.3 cos 38deg (the plane through (0, 0, 2.3)).
        CV_PROP_RW double view0Plane2Offset;
        //! Unit normal of plane 1 of view 1, lens frame. Default (0, 0, 1).
        CV_PROP_RW Vec3d view1Plane1Normal;
        //! Offset d of plane 1 of view 1, mm. Default 0.8.
        CV_PROP_RW double view1Plane1Offset;
        //! Unit normal of plane 2 of view 1, lens frame. Default normalize(+tan 38deg, 0, 1).
        CV_PROP_RW Vec3d view1Plane2Normal;
        //! Offset d of plane 2 of view 1, mm. Default 2.3 cos 38deg.
        CV_PROP_RW double view1Plane2Offset;
        //! Rotation vector (cv::Rodrigues, rad) of R in lensFromWorld: x_lens = R x_world + t. Default 0.
        CV_PROP_RW Vec3d lensFromWorldRotation;
        //! Translation t of lensFromWorld, mm. Default 0 (world frame = lens frame).
        CV_PROP_RW Vec3d lensFromWorldTranslation;
    };

    /** @brief Creates a prism model.
    @param geometry the model; the default is the canonical endoscope.
    @throws cv::Exception (StsBadArg) whose message names the Geometry field when a value is not finite, the
    image size is not positive, uSplit is not inside the image (0 < uSplit < width), a focal length is not
    positive, glassIndex < 1, a normal is zero or not unit to 1e-9, a plane is parallel to the optical axis
    (n_z = 0), or a plane is not in the field: the ray of the central pixel of a view's half does not cross
    plane 1 and then plane 2 (it misses one of them or is totally reflected).
     */
    CV_WRAP static Ptr<PrismModel> create(const PrismModel::Geometry& geometry = PrismModel::Geometry());

    //! The model's geometry (normals with n_z > 0, as stored).
    CV_WRAP virtual PrismModel::Geometry getGeometry() const = 0;
};

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_MODELS_HPP
