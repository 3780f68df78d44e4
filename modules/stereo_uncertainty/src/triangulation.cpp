// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Optimal triangulation, the algorithm T of Gorevoy et al. 2018, eq. (3)-(7).
//
// The Triangulator: its parameters, its Sigma_p's whitener and square root computed once, and its batch call.
// T itself, one point with the whitened costs of triangulation_problem.hpp minimized by the fixed-size solver
// or by cv::LMSolver, is detail::triangulatePointWith() (triangulation_solver.cpp).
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

}  // namespace

detail::SolverSettings detail::solverSettings(const Triangulator::Params& params)
{
    SolverSettings s;
    s.solver = params.solver;
    s.maxIterations = (params.criteria.type & TermCriteria::COUNT) ? params.criteria.maxCount : kDefaultMaxIterations;
    s.tolerance = (params.criteria.type & TermCriteria::EPS) ? params.criteria.epsilon : kDefaultStepTolerance;
    return s;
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
