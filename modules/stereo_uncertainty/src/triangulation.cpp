// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Optimal triangulation, the algorithm T of Gorevoy et al. 2018, eq. (3)-(7).
//
// Both costs are written as whitened least-squares residuals r(x), so that cv::LMSolver minimizes
// C(x) = |r(x)|^2 exactly:
//  - COST_REPROJECTION, eq. (4): r = Lp^-1 (p^(x) - p), Sigma_p = Lp Lp^T.
//  - COST_RAY_DISTANCE, eq. (6): b_i = (I - v_i v_i^T)(c_i - x) lies in the plane perpendicular to ray i;
//    in an orthonormal basis E_i (3x2) of that plane beta_i = E_i^T (c_i - x) and b_i = E_i beta_i. From
//    eq. (7), d(beta_i)/d(p_i) = E_i^T Jc_i - s_i E_i^T Jv_i =: M_i(s_i), s_i = v_i^T (c_i - x), so
//    Sigma_beta = M Sigma_p M^T (M block-diagonal) and b^T Sigma_b^+ b = beta^T Sigma_beta^-1 beta
//    = |Lp^-1 M^-1 beta|^2. The residual r = Lp^-1 M(x)^-1 beta(x) keeps the x-dependence of Sigma_b
//    (through s_i), so its Jacobian includes d(M^-1)/dx: d(M_i^-1 beta_i)/dx = -M_i^-1 (E_i^T + Q_i y_i v_i^T),
//    y_i = M_i^-1 beta_i, Q_i = E_i^T Jv_i.
// The unknown is scaled, x = x0 + scale * xi with scale = 1 + |x0|, so that the solver's step tolerance is
// relative to the distance of the point.
#include "precomp.hpp"
#include "array_utils.hpp"

namespace cv {
namespace stereo_uncertainty {

Triangulator::Params::Params() : cost(COST_DEFAULT), maxIterations(100), tolerance(1e-12) {}

namespace {

//! A view's ray for one observation, with what the ray-distance cost needs.
struct ViewRay
{
    Vec3d c, v;
    Matx23d Et;   // rows: orthonormal basis of the plane perpendicular to v
    Matx22d P, Q; // E^T Jc, E^T Jv: d(beta)/d(p) = P - s Q
};

//! Orthonormal basis (rows) of the plane perpendicular to the unit vector v.
Matx23d perpendicularBasis(const Vec3d& v)
{
    // Cross with the coordinate axis least aligned with v: well conditioned for every v.
    const Vec3d a = std::abs(v[0]) < std::abs(v[1]) ? (std::abs(v[0]) < std::abs(v[2]) ? Vec3d(1, 0, 0) : Vec3d(0, 0, 1))
                                                     : (std::abs(v[1]) < std::abs(v[2]) ? Vec3d(0, 1, 0) : Vec3d(0, 0, 1));
    const Vec3d e1 = normalize(v.cross(a));
    const Vec3d e2 = v.cross(e1);
    return Matx23d(e1[0], e1[1], e1[2], e2[0], e2[1], e2[2]);
}

/** Least-squares closest point to all rays (the "midpoint" for two): sum_i (I - v_i v_i^T)(x - c_i) = 0.
Returns STATUS_PARALLEL_RAYS when the normal matrix is (nearly) singular. */
int midpoint(const std::vector<ViewRay>& rays, Vec3d& x)
{
    Matx33d A = Matx33d::zeros();
    Vec3d b(0, 0, 0);
    for (const ViewRay& r : rays)
    {
        const Matx33d Pi = Matx33d::eye() - r.v * r.v.t();
        A += Pi;
        b += Pi * r.c;
    }
    Matx31d w;
    Matx33d U, Vt;
    SVD::compute(A, w, U, Vt);
    // The smallest eigenvalue is about theta^2/2 for two rays at angle theta: 1e-12 means theta < 1.4e-6 rad.
    if (!(w(2) > 1e-12 * w(0)))
        return STATUS_PARALLEL_RAYS;
    x = A.solve(b, DECOMP_CHOLESKY);
    return STATUS_OK;
}

class TriangulatorImpl CV_FINAL : public Triangulator
{
public:
    TriangulatorImpl(const Ptr<ImageFormationModel>& model, const Mat& cov, const Params& params)
        : model_(model), numViews_(model->numViews()), params_(params), cov_(cov)
    {
        cost_ = params.cost == COST_DEFAULT ? (model->hasExplicitForward() ? COST_REPROJECTION : COST_RAY_DISTANCE)
                                            : params.cost;
        const int n = 2 * numViews_;
        Eigen::MatrixXd S(n, n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                S(i, j) = cov.at<double>(i, j);
        Eigen::LLT<Eigen::MatrixXd> llt(S);
        CV_Assert(llt.info() == Eigen::Success);  // checked positive definite by the caller
        const Eigen::MatrixXd Linv = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
        whiten_.create(n, n, CV_64F);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                whiten_.at<double>(i, j) = Linv(i, j);
    }

    Ptr<ImageFormationModel> getModel() const CV_OVERRIDE { return model_; }
    int getCost() const CV_OVERRIDE { return cost_; }
    Mat getImagePointCov() const CV_OVERRIDE { return cov_.clone(); }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.Triangulator"; }

    int triangulatePoint(const double* imagePoints, Vec3d& worldPoint,
                         const Vec3d* initialGuess = 0) const CV_OVERRIDE;
    void triangulate(InputArray imagePoints, OutputArray worldPoints, OutputArray status) const CV_OVERRIDE;

private:
    Ptr<ImageFormationModel> model_;
    int numViews_;
    int cost_;
    Params params_;
    Mat cov_;     // Sigma_p, 2N x 2N
    Mat whiten_;  // Lp^-1, 2N x 2N lower triangular
};

//! Whitened residuals of either cost, as cv::LMSolver wants them. x = x0 + scale * param.
class CostCallback CV_FINAL : public LMSolver::Callback
{
public:
    CostCallback(const ImageFormationModel& model, int cost, const Mat& whiten, const double* imagePoints,
                 const std::vector<ViewRay>& rays, const Vec3d& x0, double scale)
        : model_(model), cost_(cost), whiten_(whiten), p_(imagePoints), rays_(rays), x0_(x0), scale_(scale)
    {}

    Vec3d point(const Mat& param) const
    {
        const double* q = param.ptr<double>();
        return x0_ + scale_ * Vec3d(q[0], q[1], q[2]);
    }

    //! Unwhitened residual e (2N) and d(e)/dx (2N x 3) at x; false where the cost is undefined.
    bool raw(const Vec3d& x, Mat& e, Mat* J) const
    {
        const int n = (int)rays_.size();
        e.create(2 * n, 1, CV_64F);
        if (J) J->create(2 * n, 3, CV_64F);
        for (int i = 0; i < n; ++i)
        {
            Vec2d y;
            Matx23d dy;
            if (cost_ == COST_REPROJECTION)
            {
                Vec2d proj;
                if (model_.projectPoint(i, x, proj, J ? &dy : 0) != STATUS_OK)
                    return false;
                y = proj - Vec2d(p_[2 * i], p_[2 * i + 1]);
            }
            else
            {
                const ViewRay& r = rays_[i];
                const Vec3d d = r.c - x;
                const double s = r.v.dot(d);
                const Matx22d M = r.P - s * r.Q;
                const double det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
                if (!(std::abs(det) > 0))
                    return false;
                const Matx22d Minv = M.inv();
                y = Minv * (r.Et * d);
                if (J)
                    dy = -1.0 * (Minv * (r.Et + (r.Q * y) * r.v.t()));
            }
            e.at<double>(2 * i) = y[0];
            e.at<double>(2 * i + 1) = y[1];
            if (J)
                for (int a = 0; a < 2; ++a)
                    for (int b = 0; b < 3; ++b)
                        J->at<double>(2 * i + a, b) = dy(a, b);
        }
        return true;
    }

    bool compute(InputArray param, OutputArray err, OutputArray J) const CV_OVERRIDE
    {
        Mat e, Je;
        if (!raw(point(param.getMat()), e, J.needed() ? &Je : 0))
            return false;
        err.create(e.rows, 1, CV_64F);
        Mat errm = err.getMat();
        gemm(whiten_, e, 1, noArray(), 0, errm);
        if (J.needed())
        {
            J.create(e.rows, 3, CV_64F);
            Mat Jm = J.getMat();
            gemm(whiten_, Je, scale_, noArray(), 0, Jm);
        }
        return true;
    }

private:
    const ImageFormationModel& model_;
    int cost_;
    const Mat& whiten_;
    const double* p_;
    const std::vector<ViewRay>& rays_;
    Vec3d x0_;
    double scale_;
};

int TriangulatorImpl::triangulatePoint(const double* imagePoints, Vec3d& worldPoint, const Vec3d* initialGuess) const
{
    for (int i = 0; i < 2 * numViews_; ++i)
        if (!std::isfinite(imagePoints[i]))
            return STATUS_INVALID_INPUT;
    if (initialGuess && !(std::isfinite((*initialGuess)[0]) && std::isfinite((*initialGuess)[1]) &&
                          std::isfinite((*initialGuess)[2])))
        return STATUS_INVALID_INPUT;

    // Rays of the observations: the start point, and the weights of the ray-distance cost.
    std::vector<ViewRay> rays(numViews_);
    const bool needJacobian = cost_ == COST_RAY_DISTANCE;
    for (int i = 0; i < numViews_; ++i)
    {
        Ray ray;
        Matx<double, 6, 2> J;
        const int st = model_->backprojectPoint(i, Vec2d(imagePoints[2 * i], imagePoints[2 * i + 1]), ray,
                                                needJacobian ? &J : 0);
        if (st != STATUS_OK)
            return st;
        ViewRay& r = rays[i];
        r.c = ray.c;
        r.v = ray.v;
        if (needJacobian)
        {
            r.Et = perpendicularBasis(r.v);
            const Matx32d Jc = J.get_minor<3, 2>(0, 0), Jv = J.get_minor<3, 2>(3, 0);
            r.P = r.Et * Jc;
            r.Q = r.Et * Jv;
        }
    }

    Vec3d x0;
    if (initialGuess)
        x0 = *initialGuess;
    else
    {
        const int st = midpoint(rays, x0);
        if (st != STATUS_OK)
            return st;
    }
    const double scale = 1.0 + norm(x0);

    Ptr<CostCallback> cb = makePtr<CostCallback>(*model_, cost_, whiten_, imagePoints, rays, x0, scale);
    Mat param = Mat::zeros(3, 1, CV_64F);
    const int iters = LMSolver::create(cb, params_.maxIterations, params_.tolerance)->run(param);
    if (iters < 0 && iters != -params_.maxIterations)
        return cost_ == COST_REPROJECTION ? STATUS_BEHIND_VIEW : STATUS_NO_CONVERGENCE;  // the cost became undefined
    const Vec3d x = cb->point(param);

    // Converged means the Gauss-Newton step at the result is negligible (LMSolver also stops on a tiny
    // damped step far from the optimum, or after maxIterations).
    Mat r, J;
    if (!cb->compute(param, r, J))
        return STATUS_NO_CONVERGENCE;
    Mat step;
    if (!solve(J.t() * J, J.t() * r, step, DECOMP_CHOLESKY))
        return STATUS_PARALLEL_RAYS;
    if (!(norm(step, NORM_INF) <= 1e-8))  // relative to 1 + |x0|, as param is
        return STATUS_NO_CONVERGENCE;

    // In front of every view: beyond the start of each ray.
    for (const ViewRay& ray : rays)
        if (!(ray.v.dot(x - ray.c) > 0))
            return STATUS_BEHIND_VIEW;
    worldPoint = x;
    return STATUS_OK;
}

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
        for (int i = range.start; i < range.end; ++i)
        {
            Vec3d x;
            const int st = triangulatePoint(P.ptr<double>(i), x);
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
    if (params.maxIterations < 1)
        CV_Error(Error::StsOutOfRange, format("params.maxIterations must be >= 1, got %d", params.maxIterations));
    if (!(params.tolerance > 0 && std::isfinite(params.tolerance)))
        CV_Error(Error::StsOutOfRange, format("params.tolerance must be positive and finite, got %g", params.tolerance));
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
    const Mat p1 = detail::toPointMatrix(imagePoints1, 2, "imagePoints1");
    const Mat p2 = detail::toPointMatrix(imagePoints2, 2, "imagePoints2");
    if (p1.rows != p2.rows)
        CV_Error(Error::StsBadSize, format("imagePoints1 and imagePoints2 must have the same number of points, got %d and %d",
                                           p1.rows, p2.rows));
    Mat stacked(p1.rows, 4, CV_64F);
    if (p1.rows > 0)
        hconcat(p1, p2, stacked);
    triangulatePoints(rig, stacked, points3d, status, imagePointCov, COST_REPROJECTION);
}

}  // namespace stereo_uncertainty
}  // namespace cv
