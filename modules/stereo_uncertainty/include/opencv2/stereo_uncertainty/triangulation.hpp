// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_TRIANGULATION_HPP
#define OPENCV_STEREO_UNCERTAINTY_TRIANGULATION_HPP

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty/models.hpp"

namespace cv {
namespace stereo_uncertainty {

//! @addtogroup stereo_uncertainty_triangulation
//! @{

//! The cost minimized by triangulation (the algorithm T of @cite Gorevoy2018, eq. (3)-(7)).
enum TriangulationCost
{
    /** The model's natural cost: COST_REPROJECTION when ImageFormationModel::hasExplicitForward(),
    COST_RAY_DISTANCE otherwise. */
    COST_DEFAULT = -1,
    /** Eq. (4): the Mahalanobis reprojection error (p - p^(x))^T Sigma_p^-1 (p - p^(x)) over all views
    (maximum likelihood for Gaussian image noise). Uses the forward map. */
    COST_REPROJECTION = 0,
    /** Eq. (5)-(7): the offsets b_i = (I - v_i v_i^T)(c_i - x) of x from each view's ray, weighted by the
    pseudo-inverse of Sigma_b(x), the image noise propagated through the ray Jacobian. Sigma_b is
    re-evaluated at x (the cost is minimized with its x-dependence, not by freezing the weights). Uses the
    inverse map. */
    COST_RAY_DISTANCE = 1
};

//! The minimizer of the triangulation cost (Triangulator::Params::solver). Both find the same optimum.
enum TriangulationSolver
{
    /** Levenberg-Marquardt on the 3x3 normal equations in fixed-size types (Matx, cv::solve with
    DECOMP_CHOLESKY, stack buffers: no heap allocation per point for up to 8 views), Marquardt's diagonal
    damping with the gain-ratio update of the damping factor. A trial step where the cost is undefined (the
    trial point behind a view, or not projectable) or not lower is rejected and the damping raised, so an
    overshoot does not fail the point. The default. */
    SOLVER_FIXED_SIZE = 0,
    /** cv::LMSolver (the reference). A trial step where the cost is undefined stops it: the point then fails
    with STATUS_BEHIND_VIEW (reprojection cost) or STATUS_NO_CONVERGENCE (ray-distance cost). */
    SOLVER_LMSOLVER = 1
};

/** @brief Optimal triangulation of one world point from its image points in all views of a model.

Minimizes the chosen #TriangulationCost with Levenberg-Marquardt (#TriangulationSolver: a fixed-size
solver by default, or cv::LMSolver) and analytic Jacobians, started from the midpoint of the views' rays
(least-squares closest point to all rays). Either way a result is STATUS_OK only where the Gauss-Newton step
at it is below 1e-8 (1 + |x0|) mm and it lies in front of every view.

**Image-point covariance** Sigma_p refers to the stacked image points (u0, v0, u1, v1, ...) of one world
point, px^2. It may be given as empty (identity: sigma_p = 1 px), 1x1 (sigma_p^2 times the identity),
2N x 2 (the 2x2 block of each view, stacked; views independent) or 2N x 2N (full). It must be symmetric
positive definite.

**Thread safety.** Immutable after create(); the const methods may be called concurrently.
 */
class CV_EXPORTS_W Triangulator : public Algorithm
{
public:
    //! Settings of the triangulation: the cost and the convergence of Levenberg-Marquardt.
    struct CV_EXPORTS_W_SIMPLE Params
    {
        //! The defaults below.
        CV_WRAP Params();
        //! A #TriangulationCost. Default COST_DEFAULT.
        CV_PROP_RW int cost;
        /** Termination of Levenberg-Marquardt (either #TriangulationSolver), as in calib3d: criteria.maxCount is the maximum
        number of iterations (TermCriteria::COUNT; trial steps, accepted or not, for SOLVER_FIXED_SIZE), criteria.epsilon the step below which it stops
        (TermCriteria::EPS), relative to 1 + |x| (mm). A part whose flag is not set takes its default. Default
        TermCriteria(COUNT + EPS, 100, 1e-12), so that noise-free points come back to about 1e-10 of their
        distance. */
        CV_PROP_RW TermCriteria criteria;
        //! A #TriangulationSolver. Default SOLVER_FIXED_SIZE.
        CV_PROP_RW int solver;
    };

    /** @brief Creates a triangulator for a model.
    @param model the image formation model (N >= 2 views).
    @param imagePointCov Sigma_p in one of the forms above (px^2).
    @param params cost and convergence settings.
    @throws cv::Exception naming the argument for a null model, fewer than 2 views, a covariance of the
    wrong size, not symmetric positive definite, or not finite, and naming params.criteria when neither
    TermCriteria::COUNT nor TermCriteria::EPS is set, maxCount < 1 or epsilon is not positive and finite, and
    params.solver when it is not a #TriangulationSolver.
     */
    CV_WRAP static Ptr<Triangulator> create(const Ptr<ImageFormationModel>& model,
                                            InputArray imagePointCov = noArray(),
                                            const Triangulator::Params& params = Triangulator::Params());

    //! The model.
    CV_WRAP virtual Ptr<ImageFormationModel> getModel() const = 0;
    //! The cost actually used (COST_DEFAULT resolved), a #TriangulationCost.
    CV_WRAP virtual int getCost() const = 0;
    //! Sigma_p as a full 2N x 2N CV_64F matrix.
    CV_WRAP virtual Mat getImagePointCov() const = 0;
    //! The parameters it was created with.
    CV_WRAP virtual Triangulator::Params getParams() const = 0;

    /** @brief Triangulates one point (the core, used in hot loops).
    @param imagePoints the 2N stacked image points (u0, v0, u1, v1, ...), px.
    @param worldPoint output, world frame, mm (valid only when STATUS_OK is returned).
    @param initialGuess optional starting point (world frame, mm); the midpoint of the rays if null.
    @return a #Status: STATUS_OK, STATUS_BEHIND_VIEW (the optimum lies behind a view),
    STATUS_PARALLEL_RAYS, STATUS_NO_CONVERGENCE, STATUS_INVALID_INPUT (non-finite input), or the
    back-projection failure of an image point.
     */
    virtual int triangulatePoint(const double* imagePoints, Vec3d& worldPoint,
                                 const Vec3d* initialGuess = 0) const = 0;

    /** @brief Triangulates many points, in parallel (cv::parallel_for_); results do not depend on the
    number of threads.
    @param imagePoints M x 2N CV_64F or CV_32F, one world point's stacked image points per row, px.
    @param worldPoints output M x 3 CV_64F, world frame, mm (NaN where the status is not STATUS_OK).
    @param status optional output M x 1 CV_32S, a #Status per point.
     */
    CV_WRAP virtual void triangulate(InputArray imagePoints, OutputArray worldPoints,
                                     OutputArray status = noArray()) const = 0;
};

/** @brief Optimal triangulation of many points (a one-call wrapper around Triangulator).
@param model the image formation model.
@param imagePoints M x 2N, stacked image points per row, px.
@param worldPoints output M x 3 CV_64F, world frame, mm.
@param status optional output M x 1 CV_32S #Status.
@param imagePointCov Sigma_p, as for Triangulator::create().
@param cost a #TriangulationCost.
@sa Triangulator
 */
CV_EXPORTS_W void triangulatePoints(const Ptr<ImageFormationModel>& model, InputArray imagePoints,
                                    OutputArray worldPoints, OutputArray status = noArray(),
                                    InputArray imagePointCov = noArray(), int cost = COST_DEFAULT);

/** @brief Optimal two-camera triangulation with cv::stereoCalibrate's arguments.

Unlike cv::triangulatePoints (linear DLT on undistorted points), this minimizes the reprojection error in
the distorted images (eq. (4) of @cite Gorevoy2018).
@param cameraMatrix1 3x3 camera matrix of camera 1, px.
@param distCoeffs1 distortion of camera 1 (4, 5, 8, 12 or 14 coefficients, or empty).
@param cameraMatrix2 3x3 camera matrix of camera 2.
@param distCoeffs2 distortion of camera 2.
@param R rotation from camera-1 to camera-2 coordinates (3x3 or 3x1 rotation vector).
@param T translation, mm: x2 = R x1 + T.
@param imagePoints1 N points in image 1 (Nx2 or `vector<Point2f>`/`vector<Point2d>`), px.
@param imagePoints2 N points in image 2, px.
@param points3d output N x 3 CV_64F, camera-1 frame, mm.
@param status optional output N x 1 CV_32S #Status.
@param imagePointCov Sigma_p of (u1, v1, u2, v2), as for Triangulator::create().
@sa Triangulator, PinholeRigModel::create
 */
CV_EXPORTS_W void triangulateStereoPoints(InputArray cameraMatrix1, InputArray distCoeffs1,
                                          InputArray cameraMatrix2, InputArray distCoeffs2,
                                          InputArray R, InputArray T,
                                          InputArray imagePoints1, InputArray imagePoints2,
                                          OutputArray points3d, OutputArray status = noArray(),
                                          InputArray imagePointCov = noArray());

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_TRIANGULATION_HPP
