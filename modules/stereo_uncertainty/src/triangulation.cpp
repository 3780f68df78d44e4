// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Optimal triangulation, the algorithm T of Gorevoy et al. 2018, eq. (3)-(7).
//
// The costs are the whitened residuals of triangulation_problem.hpp, minimized by the fixed-size solver of
// triangulation_solver.hpp or by cv::LMSolver. For LMSolver the unknown is scaled, x = x0 + scale * xi with
// scale = 1 + |x0|, so that its step tolerance is relative to the distance of the point, as the fixed-size
// solver's is.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "triangulation_problem.hpp"
#include "triangulation_solver.hpp"

namespace cv {
namespace stereo_uncertainty {

namespace {
const int kDefaultMaxIterations = 100;        // Levenberg-Marquardt iterations (TermCriteria::COUNT)
const double kDefaultStepTolerance = 1e-12;  // relative step (TermCriteria::EPS)
}  // namespace

Triangulator::Params::Params()
    : cost(COST_DEFAULT), criteria(TermCriteria::COUNT + TermCriteria::EPS, kDefaultMaxIterations, kDefaultStepTolerance),
      solver(SOLVER_FIXED_SIZE)
{
}

namespace {

class TriangulatorImpl CV_FINAL : public Triangulator
{
public:
    TriangulatorImpl(const Ptr<ImageFormationModel>& model, const Mat& cov, const Params& params)
        : model_(model), numViews_(model->numViews()), params_(params), cov_(cov)
    {
        cost_ = params.cost == COST_DEFAULT ? (model->hasExplicitForward() ? COST_REPROJECTION : COST_RAY_DISTANCE)
                                            : params.cost;
        whiten_ = detail::whitener(cov);
        diagonalWhitener_ = detail::isDiagonalWhitener(whiten_);
        sqrtCov_ = detail::squareRoot(cov);
        settings_ = detail::solverSettings(params);
        second_ = dynamic_cast<const detail::ProjectionHessian*>(model.get());
    }

    Ptr<ImageFormationModel> getModel() const CV_OVERRIDE { return model_; }
    int getCost() const CV_OVERRIDE { return cost_; }
    Mat getImagePointCov() const CV_OVERRIDE { return cov_.clone(); }
    detail::TriangulatorInternals internals() const { return {&cov_, &whiten_, &sqrtCov_, second_, model_.get()}; }
    Params getParams() const CV_OVERRIDE { return params_; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.Triangulator"; }

    int triangulatePoint(const double* imagePoints, Vec3d& worldPoint,
                         const Vec3d* initialGuess = 0) const CV_OVERRIDE
    {
        detail::TriangulationProblem problem;
        return triangulatePointIn(problem, imagePoints, worldPoint, initialGuess);
    }
    //! triangulatePoint() with the caller's workspace (triangulate(): one per thread).
    int triangulatePointIn(detail::TriangulationProblem& problem, const double* imagePoints, Vec3d& worldPoint,
                           const Vec3d* initialGuess = 0) const
    {
        return detail::triangulatePointWith(*model_, detail::CostWeights(cost_, whiten_, diagonalWhitener_), settings_,
                                            imagePoints, worldPoint, initialGuess, problem);
    }
    void triangulate(InputArray imagePoints, OutputArray worldPoints, OutputArray status) const CV_OVERRIDE;

private:
    Ptr<ImageFormationModel> model_;
    int numViews_;
    int cost_;
    Params params_;
    Mat cov_;     // Sigma_p, 2N x 2N
    Mat whiten_;  // Lp^-1, 2N x 2N lower triangular
    bool diagonalWhitener_;  // detail::isDiagonalWhitener(whiten_)
    const detail::ProjectionHessian* second_ = 0;  // model_ as a ProjectionHessian, or null
    Mat sqrtCov_;  // detail::squareRoot(cov_), the propagators' Lp
    detail::SolverSettings settings_;  // params_ with the criteria's defaults filled in
};

//! The problem's residual as cv::LMSolver wants it, in scaled coordinates x = x0 + scale * param.
class CostCallback CV_FINAL : public LMSolver::Callback
{
public:
    CostCallback(const detail::TriangulationProblem& problem, const Vec3d& x0, double scale)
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
    const detail::TriangulationProblem& problem_;
    Vec3d x0_;
    double scale_;
};

//! cv::LMSolver from x0 (SOLVER_LMSOLVER), scale = 1 + |x0|; x is its result, not yet checked.
int minimizeWithLMSolver(const detail::TriangulationProblem& problem, const detail::SolverSettings& params,
                         const Vec3d& x0, double scale, Vec3d& x)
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
    detail::NormalEquations eq;
    Vec3d step;
    if (detail::normalEquations(problem, x, eq) && detail::solveCholesky3(eq.A, -eq.g, step) &&
        norm(step, NORM_INF) <= detail::kAcceptStep * scale)
        x += step;
    return STATUS_OK;
}

}  // namespace

detail::SolverSettings detail::solverSettings(const Triangulator::Params& params)
{
    SolverSettings s;
    s.solver = params.solver;
    s.maxIterations = (params.criteria.type & TermCriteria::COUNT) ? params.criteria.maxCount : kDefaultMaxIterations;
    s.tolerance = (params.criteria.type & TermCriteria::EPS) ? params.criteria.epsilon : kDefaultStepTolerance;
    return s;
}

//! Gauss-Newton steps tried after a fixed-size solve that acceptOptimum() refused as no_convergence.
static const int kPolishSteps = 3;

int detail::triangulatePointWith(const ImageFormationModel& model, const CostWeights& weights,
                                 const SolverSettings& params, const double* imagePoints, Vec3d& worldPoint,
                                 const Vec3d* initialGuess, TriangulationProblem& problem)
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
    detail::NormalEquations eq;
    int solved;
    if (params.solver == SOLVER_FIXED_SIZE)
        solved = detail::minimizeTriangulationCost(problem, x0, scale, params.maxIterations, params.tolerance, x, eq);
    else if ((solved = minimizeWithLMSolver(problem, params, x0, scale, x)) == STATUS_OK &&
             !detail::normalEquations(problem, x, eq))
        solved = STATUS_NO_CONVERGENCE;
    if (solved != STATUS_OK)
        return solved;
    int accepted = detail::acceptOptimum(problem, scale, x, eq);
    // Near a pole of a view's distortion (stereo_calib's first view at r / r* > 0.998) the projection's own rounding,
    // |dr_d/dr| ulp(r) fx, is far above the rounding the fixed-size solver's noise test assumes for a residual:
    // its ratios rho are noise there, it rejects the short steps and leaves on a damped one before the optimum,
    // which acceptOptimum() then refuses (0.25% of 1-px samples at (17.46, 0, 15), all of which cv::LMSolver
    // solves). Undamped Gauss-Newton steps from there reach it; the result must pass the same acceptance.
    // Only points that failed as no_convergence take this: every other result is unchanged.
    for (int k = 0; k < kPolishSteps && accepted == STATUS_NO_CONVERGENCE && params.solver == SOLVER_FIXED_SIZE; ++k)
    {
        Vec3d step;
        if (!detail::solveCholesky3(eq.A, eq.g, step))
            break;
        x -= step;
        if (!detail::normalEquations(problem, x, eq))
            break;
        accepted = detail::acceptOptimum(problem, scale, x, eq);
    }
    if (accepted != STATUS_OK)
        return accepted;
    worldPoint = x;
    return STATUS_OK;
}

detail::TriangulatorInternals detail::triangulatorInternals(const Triangulator& triangulator)
{
    // TriangulatorImpl is final: comparing the type is the dynamic_cast, at a fraction of its cost (it is on
    // the path of every propagatePoint()).
    return typeid(triangulator) == typeid(TriangulatorImpl) ? static_cast<const TriangulatorImpl&>(triangulator).internals()
                                                            : detail::TriangulatorInternals{0, 0, 0, 0, 0};
}

namespace {

void TriangulatorImpl::triangulate(InputArray imagePoints, OutputArray worldPoints, OutputArray status) const
{
    const Mat P = detail::toPointMatrix(imagePoints, 2 * numViews_, "imagePoints");
    const int m = P.rows;
    worldPoints.create(m, 3, CV_64F);
    Mat X = worldPoints.getMat();
    Mat S;
    if (status.needed())
    {
        status.create(m, 1, CV_32S);
        S = status.getMat();
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    parallel_for_(Range(0, m), [&](const Range& range) {
        detail::TriangulationProblem problem;
        for (int i = range.start; i < range.end; ++i)
        {
            Vec3d x;
            const int st = triangulatePointIn(problem, P.ptr<double>(i), x);
            for (int a = 0; a < 3; ++a)
                X.at<double>(i, a) = st == STATUS_OK ? x[a] : nan;
            if (!S.empty())
                S.at<int>(i) = st;
        }
    });
}

}  // namespace

Ptr<Triangulator> Triangulator::create(const Ptr<ImageFormationModel>& model, InputArray imagePointCov,
                                       const Triangulator::Params& params)
{
    if (!model)
        CV_Error(Error::StsNullPtr, "model must not be null");
    if (model->numViews() < 2)
        CV_Error(Error::StsBadArg, format("model must have at least 2 views to triangulate, got %d", model->numViews()));
    if (params.cost != COST_DEFAULT && params.cost != COST_REPROJECTION && params.cost != COST_RAY_DISTANCE)
        CV_Error(Error::StsOutOfRange, format("params.cost must be COST_DEFAULT, COST_REPROJECTION or COST_RAY_DISTANCE, got %d",
                                              params.cost));
    const TermCriteria& tc = params.criteria;
    if (!(tc.type & (TermCriteria::COUNT | TermCriteria::EPS)))
        CV_Error(Error::StsOutOfRange, format("params.criteria.type must set TermCriteria::COUNT and/or TermCriteria::EPS, "
                                              "got %d", tc.type));
    if ((tc.type & TermCriteria::COUNT) && tc.maxCount < 1)
        CV_Error(Error::StsOutOfRange, format("params.criteria.maxCount must be >= 1, got %d", tc.maxCount));
    if ((tc.type & TermCriteria::EPS) && !(tc.epsilon > 0 && std::isfinite(tc.epsilon)))
        CV_Error(Error::StsOutOfRange, format("params.criteria.epsilon must be positive and finite, got %g", tc.epsilon));
    if (params.solver != SOLVER_FIXED_SIZE && params.solver != SOLVER_LMSOLVER)
        CV_Error(Error::StsOutOfRange, format("params.solver must be SOLVER_FIXED_SIZE or SOLVER_LMSOLVER, got %d",
                                              params.solver));
    const Mat cov = detail::expandImagePointCov(imagePointCov, model->numViews(), "imagePointCov");
    return makePtr<TriangulatorImpl>(model, cov, params);
}

void triangulatePoints(const Ptr<ImageFormationModel>& model, InputArray imagePoints, OutputArray worldPoints,
                       OutputArray status, InputArray imagePointCov, int cost)
{
    Triangulator::Params params;
    params.cost = cost;
    Triangulator::create(model, imagePointCov, params)->triangulate(imagePoints, worldPoints, status);
}

void triangulateStereoPoints(InputArray cameraMatrix1, InputArray distCoeffs1, InputArray cameraMatrix2,
                             InputArray distCoeffs2, InputArray R, InputArray T, InputArray imagePoints1,
                             InputArray imagePoints2, OutputArray points3d, OutputArray status,
                             InputArray imagePointCov)
{
    const Ptr<PinholeRigModel> rig = PinholeRigModel::create(cameraMatrix1, distCoeffs1, cameraMatrix2, distCoeffs2,
                                                             Size(), R, T);
    const Mat stacked = detail::stackStereoImagePoints(imagePoints1, imagePoints2);
    triangulatePoints(rig, stacked, points3d, status, imagePointCov, COST_REPROJECTION);
}

}  // namespace stereo_uncertainty
}  // namespace cv
