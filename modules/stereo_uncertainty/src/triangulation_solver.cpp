// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "precomp.hpp"
#include "triangulation_solver.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

//! normalEquations(), inline into the solver.
static CV_ALWAYS_INLINE bool normalEquationsAt(const TriangulationProblem& problem, const Vec3d& x, NormalEquations& eq)
{
    if (problem.diagonalReprojection())
        return problem.diagonalReprojectionNormalEquations(x, eq.A, eq.g, eq.cost) && std::isfinite(eq.cost);
    const int n2 = 2 * problem.numViews();
    AutoBuffer<double, 4 * 2 * kFixedSolverStackViews> buf(4 * n2);
    double *r = buf.data(), *J = r + n2;
    if (!problem.residual(x, r, J))
        return false;
    double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0, g0 = 0, g1 = 0, g2 = 0, c = 0;
    for (int a = 0; a < n2; ++a)
    {
        const double j0 = J[3 * a], j1 = J[3 * a + 1], j2 = J[3 * a + 2], ra = r[a];
        a00 += j0 * j0; a01 += j0 * j1; a02 += j0 * j2;
        a11 += j1 * j1; a12 += j1 * j2; a22 += j2 * j2;
        g0 += j0 * ra; g1 += j1 * ra; g2 += j2 * ra;
        c += ra * ra;
    }
    eq.A = Matx33d(a00, a01, a02, a01, a11, a12, a02, a12, a22);
    eq.g = Vec3d(g0, g1, g2);
    eq.cost = c;
    return std::isfinite(c);
}

bool normalEquations(const TriangulationProblem& problem, const Vec3d& x, NormalEquations& eq)
{
    return normalEquationsAt(problem, x, eq);
}

/** Rounding noise of the cost |r|^2 (whitened residuals r, n2 of them): each residual carries an absolute
rounding error of about kResidualRounding (eps |pixel| / sigma_p = 1.1e-16 * 1e4 px / 0.01 px ~ 1e-10 at the
worst), so the difference of two costs is uncertain by 2 sum|r_a| delta + n2 delta^2, at most
2 sqrt(n2 cost) delta + n2 delta^2. */
static double costRoundingNoise(double cost, int n2)
{
    const double kResidualRounding = 1e-10;
    return 2 * std::sqrt(n2 * cost) * kResidualRounding + n2 * kResidualRounding * kResidualRounding;
}

/** Minimizes |r(x)|^2 from x0 (see the file comment of triangulation_solver.hpp); `scale` is 1 + |x0|. Stops when
the step, or the next one extrapolated from the contraction of the last two, is at most tolerance * scale (mm),
or after maxIterations trial steps (accepted or not). On success x is the last accepted point (plus the final
step below the tolerance) and eq the normal equations at the last accepted point. Returns STATUS_OK, or, when the
cost is undefined at x0 itself, STATUS_BEHIND_VIEW (reprojection cost) or STATUS_NO_CONVERGENCE (ray-distance
cost). */
static CV_ALWAYS_INLINE int minimizeTriangulationCost(const TriangulationProblem& problem, const Vec3d& x0, double scale,
                                                      int maxIterations, double tolerance, Vec3d& x,
                                                      NormalEquations& eq)
{
    CV_DbgAssert(scale == 1.0 + norm(x0));
    x = x0;
    if (!normalEquationsAt(problem, x, eq))
        return problem.cost() == COST_REPROJECTION ? STATUS_BEHIND_VIEW : STATUS_NO_CONVERGENCE;
    const double stepTolerance = tolerance * scale;
    const double kShortStep = 1e-6;  // of 1 + |x0|: 2 um at 2 m
    // Damping at which a step is Gauss-Newton's to 1e-5 relative: only such steps extrapolate the contraction.
    const double kGaussNewtonMu = 1e-5;
    const double kExtrapolatedShare = 0.01;
    double mu = 1e-6, nu = 2, lastStep = std::numeric_limits<double>::infinity();
    NormalEquations trial;
    for (int it = 0; it < maxIterations; ++it)
    {
        // Marquardt's scaling: (A + mu diag(A)) h = -g. diag(A) > 0 unless a coordinate does not enter the
        // cost at all; its floor keeps the damped matrix definite then.
        const double dmax = std::max(eq.A(0, 0), std::max(eq.A(1, 1), eq.A(2, 2)));
        Matx33d damped = eq.A;
        for (int a = 0; a < 3; ++a)
            damped(a, a) += mu * std::max(eq.A(a, a), 1e-12 * dmax);
        Vec3d h;
        if (!solveCholesky3(damped, -eq.g, h))
        {
            mu *= nu;
            nu *= 2;
            continue;
        }
        // Converged when this step, or the one after it as extrapolated from the contraction of the last two
        // (|h|^2 / |h_prev|: the ratio |h| / |h_prev| kept; Gauss-Newton converges linearly at a non-zero
        // residual and faster at zero), is below the tolerance; the extrapolation only below a share of it, so
        // that an underestimated contraction still leaves x within the tolerance of the optimum. The step itself is still taken, not evaluated: it is about as long as
        // the distance to the optimum that is left, and the caller's acceptance bounds it (kAcceptStep).
        const double hn = norm(h, NORM_INF);
        if (hn <= stepTolerance ||
            (hn <= kAcceptStep * scale && hn * (hn / lastStep) <= kExtrapolatedShare * stepTolerance &&
             mu <= kGaussNewtonMu))
        {
            x += h;
            break;
        }
        const Vec3d xn = x + h;
        // Predicted decrease of |r|^2 by the linear model: -(2 g^T h + h^T A h) (positive for h != 0).
        const double predicted = -(2 * eq.g.dot(h) + h.dot(eq.A * h));
        const bool defined = normalEquationsAt(problem, xn, trial);
        const double rho = defined && predicted > 0 ? (eq.cost - trial.cost) / predicted : -1;
        // Near the optimum the decrease of the cost falls below its rounding noise and rho is noise: there a
        // short step (kShortStep of the distance, where the quadratic model is exact to far below the noise) is
        // taken when the cost does not rise by more than that noise.
        const bool withinNoise = defined && hn <= kShortStep * scale &&
                                 trial.cost <= eq.cost + costRoundingNoise(eq.cost, 2 * problem.numViews());
        if (rho > 0 || withinNoise)
        {
            x = xn;
            eq = trial;
            const double t = 2 * rho - 1;
            mu *= rho > 0 ? std::max(1.0 / 3, 1 - t * t * t) : 1.0 / 3;  // rho is noise when only withinNoise
            nu = 2;
            lastStep = hn;
        }
        else
        {
            mu *= nu;
            nu *= 2;
        }
    }
    return STATUS_OK;
}

/** The acceptance test of an optimum x with normal equations eq at it, for either solver: the Gauss-Newton step
A^-1 g at the last evaluated point is at most kAcceptStep * scale mm (scale = 1 + |x0|) and x lies in front of
every view. Returns STATUS_OK, STATUS_PARALLEL_RAYS (A not positive definite), STATUS_NO_CONVERGENCE or
STATUS_BEHIND_VIEW. */
static CV_ALWAYS_INLINE int acceptOptimum(const TriangulationProblem& problem, double scale, const Vec3d& x,
                                          const NormalEquations& eq)
{
    Vec3d step;
    if (!solveCholesky3(eq.A, eq.g, step))
        return STATUS_PARALLEL_RAYS;
    if (!(norm(step, NORM_INF) <= kAcceptStep * scale))
        return STATUS_NO_CONVERGENCE;
    if (!problem.inFrontOfAllViews(x))
        return STATUS_BEHIND_VIEW;
    return STATUS_OK;
}

// ---- cv::LMSolver (SOLVER_LMSOLVER) -------------------------------------------------------------------

namespace {

//! The problem's residual as cv::LMSolver wants it, in scaled coordinates x = x0 + scale * param.
class CostCallback CV_FINAL : public LMSolver::Callback
{
public:
    CostCallback(const TriangulationProblem& problem, const Vec3d& x0, double scale)
        : problem_(problem), x0_(x0), scale_(scale)
    {}

    Vec3d point(const Mat& param) const
    {
        const double* q = param.ptr<double>();
        return x0_ + scale_ * Vec3d(q[0], q[1], q[2]);
    }

    bool compute(InputArray param, OutputArray err, OutputArray J) const CV_OVERRIDE
    {
        const int n2 = 2 * problem_.numViews();
        err.create(n2, 1, CV_64F);
        Mat r = err.getMat(), Rx;
        if (J.needed())
        {
            J.create(n2, 3, CV_64F);
            Rx = J.getMat();
        }
        if (!problem_.residual(point(param.getMat()), r.ptr<double>(), Rx.empty() ? 0 : Rx.ptr<double>()))
            return false;
        if (!Rx.empty())
            Rx *= scale_;
        return true;
    }

private:
    const TriangulationProblem& problem_;
    Vec3d x0_;
    double scale_;
};

}  // namespace

//! cv::LMSolver from x0 (SOLVER_LMSOLVER), scale = 1 + |x0|; x is its result, not yet checked.
static int minimizeWithLMSolver(const TriangulationProblem& problem, const SolverSettings& params, const Vec3d& x0,
                                double scale, Vec3d& x)
{
    Ptr<CostCallback> cb = makePtr<CostCallback>(problem, x0, scale);
    Mat param = Mat::zeros(3, 1, CV_64F);
    const int iters = LMSolver::create(cb, params.maxIterations, params.tolerance)->run(param);
    if (iters < 0 && iters != -params.maxIterations)
        return problem.cost() == COST_REPROJECTION ? STATUS_BEHIND_VIEW : STATUS_NO_CONVERGENCE;  // the cost became undefined
    // LMSolver also stops on a tiny damped step far from the optimum, or after maxIterations: the caller checks
    // the Gauss-Newton step at the result. It stops too on a relative change of the cost below the tolerance,
    // which the cost's rounding noise (~1e-12 relative) reaches up to ~1e-5 mm short of the optimum on the
    // paper rig; one Gauss-Newton step from there, when it is as short as the caller accepts, closes that gap
    // (the fixed-size solver ends at the optimum to ~1e-12 mm by itself).
    x = cb->point(param);
    NormalEquations eq;
    Vec3d step;
    if (normalEquations(problem, x, eq) && solveCholesky3(eq.A, -eq.g, step) &&
        norm(step, NORM_INF) <= kAcceptStep * scale)
        x += step;
    return STATUS_OK;
}

// ---- T ---------------------------------------------------------------------------------------------

//! Gauss-Newton steps tried after a fixed-size solve that acceptOptimum() refused as no_convergence.
static const int kPolishSteps = 3;

int triangulatePointWith(const ImageFormationModel& model, const CostWeights& weights, const SolverSettings& params,
                         const double* imagePoints, Vec3d& worldPoint, const Vec3d* initialGuess,
                         TriangulationProblem& problem)
{
    const int n2 = 2 * model.numViews();
    for (int i = 0; i < n2; ++i)
        if (!std::isfinite(imagePoints[i]))
            return STATUS_INVALID_INPUT;
    if (initialGuess && !(std::isfinite((*initialGuess)[0]) && std::isfinite((*initialGuess)[1]) &&
                          std::isfinite((*initialGuess)[2])))
        return STATUS_INVALID_INPUT;

    const int st = problem.init(model, weights, imagePoints);
    if (st != STATUS_OK)
        return st;
    Vec3d x0;
    if (initialGuess)
        x0 = *initialGuess;
    else if (problem.midpoint(x0) != STATUS_OK)
        return STATUS_PARALLEL_RAYS;
    const double scale = 1.0 + norm(x0);
    Vec3d x;
    NormalEquations eq;
    int solved;
    if (params.solver == SOLVER_FIXED_SIZE)
        solved = minimizeTriangulationCost(problem, x0, scale, params.maxIterations, params.tolerance, x, eq);
    else if ((solved = minimizeWithLMSolver(problem, params, x0, scale, x)) == STATUS_OK &&
             !normalEquations(problem, x, eq))
        solved = STATUS_NO_CONVERGENCE;
    if (solved != STATUS_OK)
        return solved;
    int accepted = acceptOptimum(problem, scale, x, eq);
    // Near a pole of a view's distortion (stereo_calib's first view at r / r* > 0.998) the projection's own rounding,
    // |dr_d/dr| ulp(r) fx, is far above the rounding the fixed-size solver's noise test assumes for a residual:
    // its ratios rho are noise there, it rejects the short steps and leaves on a damped one before the optimum,
    // which acceptOptimum() then refuses (0.25% of 1-px samples at (17.46, 0, 15), all of which cv::LMSolver
    // solves). Undamped Gauss-Newton steps from there reach it; the result must pass the same acceptance.
    // Only points that failed as no_convergence take this: every other result is unchanged.
    for (int k = 0; k < kPolishSteps && accepted == STATUS_NO_CONVERGENCE && params.solver == SOLVER_FIXED_SIZE; ++k)
    {
        Vec3d step;
        if (!solveCholesky3(eq.A, eq.g, step))
            break;
        x -= step;
        if (!normalEquations(problem, x, eq))
            break;
        accepted = acceptOptimum(problem, scale, x, eq);
    }
    if (accepted != STATUS_OK)
        return accepted;
    worldPoint = x;
    return STATUS_OK;
}

bool triangulateFromStart(const ImageFormationModel& model, const BackprojectionDomain& domain,
                          const CostWeights& weights, const SolverSettings& params, const double* imagePoints,
                          const Vec3d& x0, double maxCost, double maxMove, Vec3d& worldPoint,
                          TriangulationProblem& problem)
{
    CV_DbgAssert(weights.cost == COST_REPROJECTION && params.solver == SOLVER_FIXED_SIZE);
    if (problem.init(model, weights, imagePoints, false, false) != STATUS_OK)
        return false;
    const double scale = 1.0 + norm(x0);
    Vec3d x, step;
    NormalEquations eq;
    if (minimizeTriangulationCost(problem, x0, scale, params.maxIterations, params.tolerance, x, eq) != STATUS_OK ||
        !solveCholesky3(eq.A, eq.g, step) || !(norm(step, NORM_INF) <= kAcceptStep * scale) || !(eq.cost <= maxCost) ||
        !(norm(x - x0, NORM_INF) <= maxMove * scale))
        return false;
    // acceptOptimum()'s front test without the rays: each view images x (camera-frame depth > 0, inside the fold
    // radius); with the cost bounded, x lies along each observed ray, so v . (x - c) > 0 as well.
    for (int i = 0; i < model.numViews(); ++i)
        if (!domain.imagesPoint(i, x))
            return false;
    worldPoint = x;
    return true;
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv
