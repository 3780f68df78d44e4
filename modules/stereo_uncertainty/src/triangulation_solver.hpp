// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// T for one point, detail::triangulatePointWith(): the triangulation costs (eq. 4 and eq. 6 of Gorevoy et al.
// 2018) minimized from the midpoint of the rays by cv::LMSolver or by the fixed-size inner solver, and one
// acceptance test of the optimum for both. The fixed-size solver:
// Levenberg-Marquardt on the whitened residual r(x) of a TriangulationProblem, whose unknown is one world
// point, so that the normal equations are 3x3 (Matx33d, solved by cv::solve's DECOMP_CHOLESKY kernel) and the residual and
// its Jacobian (2N and 2N x 3 values) live in stack buffers: no heap allocation per point for up to
// kFixedSolverStackViews views (the problem itself keeps 4 views on the stack).
//
// The damping follows Madsen, Nielsen & Tingleff, "Methods for non-linear least squares problems" (2004),
// section 3.2, with Marquardt's scaling (A + mu diag(A)) h = -g: a trial step is accepted only where the cost
// is defined and lower (gain ratio rho > 0), then mu *= max(1/3, 1 - (2 rho - 1)^3); a trial step where the
// cost is undefined (e.g. an overshoot behind a view) or not lower is rejected and mu *= nu, nu *= 2. The
// start is the midpoint of the rays, close to the optimum, so mu starts small (1e-6: nearly Gauss-Newton).
#ifndef OPENCV_STEREO_UNCERTAINTY_TRIANGULATION_SOLVER_HPP
#define OPENCV_STEREO_UNCERTAINTY_TRIANGULATION_SOLVER_HPP

#include "backprojection_domain.hpp"
#include "projection_hessian.hpp"
#include "triangulation_problem.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

//! Views whose residual and Jacobian the solver keeps on the stack (more views use the heap).
const int kFixedSolverStackViews = 8;

//! The longest Gauss-Newton step, relative to 1 + |x0|, at an accepted optimum (acceptOptimum()).
const double kAcceptStep = 1e-8;

//! The 3x3 normal equations of |r|^2 at a point: A = Rx^T Rx, g = Rx^T r, and cost = |r|^2.
struct NormalEquations
{
    Matx33d A;
    Vec3d g;
    double cost = 0;
};

//! The normal equations at x; false where the cost is undefined there (see TriangulationProblem::residual).
bool normalEquations(const TriangulationProblem& problem, const Vec3d& x, NormalEquations& eq);

//! Triangulator::Params as the solvers use them: the #TriangulationSolver, and the criteria with their defaults filled in.
struct SolverSettings
{
    int solver;
    int maxIterations;
    double tolerance;
};
SolverSettings solverSettings(const Triangulator::Params& params);

/** Triangulator::triangulatePoint() of a triangulator of `model` with the weights of its cost (the resolved cost
and the whitener W of its Sigma_p, whitener()) and params: for callers that triangulate with many models or
parameter sets (the propagators' drawn calibrations) without a Triangulator for each. `problem` is the
caller's workspace, initialized anew for the point (one per thread, reused from point to point). */
int triangulatePointWith(const ImageFormationModel& model, const CostWeights& weights, const SolverSettings& params,
                         const double* imagePoints, Vec3d& worldPoint, const Vec3d* initialGuess,
                         TriangulationProblem& problem);

/** The fixed-size solve of the reprojection cost from x0 without back-projecting the image points
(PointSetProblem::LinearStart): true, with the optimum in worldPoint, only when the solve ends where T's would
(its acceptance step test) with a whitened cost of at most maxCost, within maxMove (1 + |x0|) of x0, and every
view images the result (domain.imagesPoint(): in front of it, inside its fold radius); false says nothing (the
caller runs T). */
bool triangulateFromStart(const ImageFormationModel& model, const BackprojectionDomain& domain,
                          const CostWeights& weights, const SolverSettings& params, const double* imagePoints,
                          const Vec3d& x0, double maxCost, double maxMove, Vec3d& worldPoint,
                          TriangulationProblem& problem);

/** What the module's Triangulator::create() computed once from its Sigma_p: Sigma_p itself, its whitener W
(whitener()) and its square root (squareRoot()). All null for another implementation of Triangulator. */
struct TriangulatorInternals
{
    const Mat* imagePointCov;
    const Mat* whiten;
    const Mat* sqrtImagePointCov;
    const ProjectionHessian* secondDerivatives;  //!< its model as a ProjectionHessian (null when it is none)
    //! Its model, without getModel()'s Ptr copy: that copy's atomic reference count, shared by every row of a
    //! batch, is a cache line the threads take from each other per row.
    const ImageFormationModel* model;
};
TriangulatorInternals triangulatorInternals(const Triangulator& triangulator);

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_TRIANGULATION_SOLVER_HPP
