// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The triangulation cost of one world point as a whitened least-squares residual r(x), shared by the
// Triangulator (which minimizes |r|^2 with cv::LMSolver) and the linearization propagator (which needs
// dr/dx, dr/dp and dr/dk at the optimum).
//
//  - COST_REPROJECTION, eq. (4):  r = W (p^(x, k) - p),  W = Lp^-1, Sigma_p = Lp Lp^T.
//  - COST_RAY_DISTANCE, eq. (6):  b_i = (I - v_i v_i^T)(c_i - x) lies in the plane perpendicular to ray i. In an
//    orthonormal basis E_i (3x2) of that plane beta_i = E_i^T (c_i - x), b_i = E_i beta_i. From eq. (7),
//    d(beta_i)/d(p_i) = E_i^T Jc_i - s_i E_i^T Jv_i =: M_i(s_i) with s_i = v_i^T (c_i - x), so
//    Sigma_beta = M Sigma_p M^T (M block-diagonal, 2N x 2N) and
//        b^T Sigma_b^+ b = beta^T Sigma_beta^-1 beta = |W M(x)^-1 beta(x)|^2,
//    i.e. r = W y with y_i = M_i^-1 beta_i, a "pixel-space" offset of x from ray i. Sigma_b keeps its
//    dependence on x (through s_i): dy_i/dx = -M_i^-1 (E_i^T + Q_i y_i v_i^T), Q_i = E_i^T Jv_i.
//
// Input Jacobians at a zero residual (x on every ray, as for the true point of a design study):
//    reprojection: dr/dp = -W, dr/dk = W dp^/dk;
//    ray distance: dr/dp = W (beta_i = 0 kills the derivative of M; the basis' derivative gives the
//                  -s E^T dv term already in M: dbeta/dp = M),
//                  dr/dk = W M^-1 dbeta/dk, dbeta_i/dk = E_i^T dc_i/dk - s_i E_i^T dv_i/dk.
// Away from a zero residual these are the Gauss-Newton parts only; the linearization then takes H from
// hessian() (closed form) and differentiates the gradient numerically where it must (linearization_propagator.cpp).
#ifndef OPENCV_STEREO_UNCERTAINTY_TRIANGULATION_PROBLEM_HPP
#define OPENCV_STEREO_UNCERTAINTY_TRIANGULATION_PROBLEM_HPP

#include <vector>

#include "opencv2/stereo_uncertainty/models.hpp"
#include "opencv2/stereo_uncertainty/triangulation.hpp"
#include "projection_hessian.hpp"
#include "ray_geometry.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

/** x = A^-1 b for a symmetric positive definite 3x3 A: cv::Cholesky's algorithm (cv::solve's DECOMP_CHOLESKY
kernel, as Matx::solve calls it; OpenCV's CholImpl) written out for 3x3, the same operations in the same order
and so the same result bit for bit (test_triangulation_solver.cpp checks it against cv::Cholesky), without its
generic loops, HAL dispatch and trace region (~700 instructions per 3x3 solve, most of a Monte Carlo sample's
solver time). Fails, as cv::Cholesky does, when a pivot is below DBL_EPSILON; reads the lower triangle. */
inline bool solveCholesky3(const Matx33d& A, const Vec3d& b, Vec3d& x)
{
    const double eps = std::numeric_limits<double>::epsilon();
    // L with its reciprocal diagonal, row by row.
    double s = A(0, 0);
    if (s < eps)
        return false;
    const double d0 = 1. / std::sqrt(s);
    const double l10 = A(1, 0) * d0;
    s = A(1, 1);
    s -= l10 * l10;
    if (s < eps)
        return false;
    const double d1 = 1. / std::sqrt(s);
    const double l20 = A(2, 0) * d0;
    s = A(2, 1);
    s -= l20 * l10;
    const double l21 = s * d1;
    s = A(2, 2);
    s -= l20 * l20;
    s -= l21 * l21;
    if (s < eps)
        return false;
    const double d2 = 1. / std::sqrt(s);
    // L y = b, then L^T x = y.
    double y0 = b[0] * d0;
    s = b[1];
    s -= l10 * y0;
    double y1 = s * d1;
    s = b[2];
    s -= l20 * y0;
    s -= l21 * y1;
    const double y2 = s * d2;
    const double x2 = y2 * d2;
    s = y1;
    s -= l21 * x2;
    const double x1 = s * d1;
    s = y0;
    s -= l20 * x2;
    s -= l10 * x1;
    x = Vec3d(s * d0, x1, x2);
    return true;
}

//! One view's ray (c, v) for one observation, with what the ray-distance cost needs.
struct ViewRay : Ray
{
    Matx23d Et;   //!< rows: an orthonormal basis of the plane perpendicular to v
    Matx22d P, Q; //!< E^T Jc and E^T Jv: d(beta)/d(p) = P - s Q
    std::vector<double> dParams;  //!< d(c, v)/dk, 6 x numParams row-major (only when asked for)
};

/** The weights of a triangulation cost as a caller holds them for many points: the (resolved, not COST_DEFAULT)
cost, the whitener W = Lp^-1 (2N x 2N lower triangular; the caller keeps it) and whether W is diagonal
(isDiagonalWhitener(), decided once instead of per point). */
struct CostWeights
{
    CostWeights(int cost_, const Mat& whiten_, bool diagonal_) : cost(cost_), whiten(&whiten_), diagonal(diagonal_) {}
    int cost;
    const Mat* whiten;
    bool diagonal;
};

//! Whether the lower-triangular whitener W is diagonal (its strict lower part zero: independent image coordinates).
CV_EXPORTS bool isDiagonalWhitener(const Mat& whiten);

//! Exported for the white-box tests of its derivatives (test_triangulation_solver.cpp); not a public API.
class CV_EXPORTS TriangulationProblem
{
public:
    /** Back-projects the 2N stacked image points p. `cost` is COST_REPROJECTION or COST_RAY_DISTANCE;
    `whiten` is W = Lp^-1 (2N x 2N); the problem keeps pointers to W and p, which must outlive it. With `withParamJacobians` the rays' d(c, v)/dk are kept for
    inputJacobians(). With `backproject` false (COST_REPROJECTION only) there are no rays: residual(), hessian()
    and inputJacobians() need none, midpoint() and inFrontOfAllViews() must not be called. Returns a #Status (the
    first back-projection failure). */
    int init(const ImageFormationModel& model, int cost, const Mat& whiten, const double* p,
             bool withParamJacobians = false, bool backproject = true)
    {
        return init(model, CostWeights(cost, whiten, isDiagonalWhitener(whiten)), p, withParamJacobians, backproject);
    }
    /** The same with the weights' diagonality known. A problem may be initialized again and again (one per
    thread for many points): every init() replaces all of the previous one. */
    int init(const ImageFormationModel& model, const CostWeights& weights, const double* p,
             bool withParamJacobians = false, bool backproject = true);

    //! Least-squares closest point to all rays; STATUS_PARALLEL_RAYS when it is not determined.
    int midpoint(Vec3d& x) const;

    /** Whitened residual r (2N) and, if Rx is not null, dr/dx (2N x 3 CV_64F) at x. False where the cost is
    undefined (a view cannot project x; M_i singular). */
    bool residual(const Vec3d& x, Mat& r, Mat* Rx) const;
    //! The same into caller buffers: r (2N values), Rx (2N x 3 row-major, or null). No allocation.
    bool residual(const Vec3d& x, double* r, double* Rx) const;

    /** For the reprojection cost with a diagonal W (independent image coordinates) only, see
    diagonalReprojection(): A = Rx^T Rx (symmetric, from its upper triangle), g = Rx^T r and c = |r|^2 at x in one
    pass over the views, without residual()'s buffers: the same products and sums in the same order as
    residual() and their accumulation row by row, so the same values. False where the cost is undefined. */
    bool diagonalReprojectionNormalEquations(const Vec3d& x, Matx33d& A, Vec3d& g, double& c) const;
    //! Whether diagonalReprojectionNormalEquations() applies.
    bool diagonalReprojection() const { return cost_ == COST_REPROJECTION && diagonalWhitener_; }

    /** The residual r and Rx as residual() and, in closed form, H = dPhi/dx = Rx^T Rx + sum_a r_a d2r_a/dx2 of
    Phi = Rx^T r (half the gradient of |r|^2): with w = W^T r,
     - reprojection: sum_b w_b d2p^_b/dx2, from a model that implements ProjectionHessian;
     - ray distance: d2y_i/dx_j dx_k = -(v_k G_i D_j + v_j G_i D_k) with G_i = M_i^-1 Q_i and D = dy_i/dx (the
       ray is fixed, only s_i = v_i^T (c_i - x) in M_i and x itself vary), so the sum is -(u_i v_i^T + v_i u_i^T),
       u_i = D^T G_i^T w_i.
    `second` is the problem's model as a ProjectionHessian (the reprojection cost only; ignored otherwise).
    Returns 1, 0 where the cost is undefined at x, or -1 (nothing computed) for a reprojection cost without
    `second` (a model without closed-form second derivatives). */
    int hessian(const Vec3d& x, const ProjectionHessian* second, double* r, double* Rx, Matx33d& H) const;

    /** dr/dp (2N x 2N) and, if Rk is not null, dr/dk (2N x numParams) at x: exact at a zero residual, the
    Gauss-Newton parts otherwise (see the file comment). Rk needs init(..., withParamJacobians = true). */
    bool inputJacobians(const Vec3d& x, Mat& Rp, Mat* Rk) const;

    //! Whether x lies beyond the start of every ray (in front of every view).
    bool inFrontOfAllViews(const Vec3d& x) const;

    /** COST_REPROJECTION only: residual() now uses `model` (same views and parameter count), without
    back-projecting again; the rays (midpoint(), inFrontOfAllViews()) stay those of the model of init(). The
    reprojection residual depends on the model only through projectPoint(), so this is init(model, ...) for it. */
    void rebindReprojectionModel(const ImageFormationModel& model)
    {
        CV_DbgAssert(cost_ == COST_REPROJECTION && model.numViews() == numViews_);
        model_ = &model;
    }

    int numViews() const { return numViews_; }
    int cost() const { return cost_; }

private:
    //! H = Rx^T Rx + (S + S^T) / 2 (hessian()).
    void gaussNewtonPlusSecondOrder(const double* Rx, const Matx33d& S, Matx33d& H) const;
    //! r = W e and, if Rx, Rx = W Je (Je 2N x 3 row-major).
    void whiten(const double* e, const double* Je, double* r, double* Rx) const;

    const ImageFormationModel* model_ = nullptr;
    int cost_ = COST_REPROJECTION;
    const Mat* whiten_ = nullptr;  // W of init(), which the caller keeps (as p)
    bool diagonalWhitener_ = false;  // W diagonal (independent image coordinates): r = diag(W) e
    const double* p_ = nullptr;
    int numViews_ = 0;
    AutoBuffer<ViewRay, 4> rays_;  // on the stack for up to 4 views: no allocation per point
};

// The members on T's path per point, inline (CV_ALWAYS_INLINE) into it: without the calls' register saves and
// argument passing, ~4% of a Monte Carlo sample's instructions. The same code and so the same values.

CV_ALWAYS_INLINE int TriangulationProblem::init(const ImageFormationModel& model, const CostWeights& weights,
                                                 const double* p, bool withParamJacobians, bool backproject)
{
    const int cost = weights.cost;
    CV_DbgAssert(backproject || cost == COST_REPROJECTION);
    CV_DbgAssert(weights.diagonal == isDiagonalWhitener(*weights.whiten));
    model_ = &model;
    cost_ = cost;
    whiten_ = weights.whiten;
    diagonalWhitener_ = weights.diagonal;
    p_ = p;
    const int n = model.numViews();
    numViews_ = n;
    if (!backproject)
        return STATUS_OK;
    rays_.allocate(n);
    if (cost != COST_RAY_DISTANCE)
    {
        // The reprojection cost needs the rays only (the midpoint, inFrontOfAllViews()): no Jacobians.
        for (int i = 0; i < n; ++i)
        {
            ViewRay& r = rays_[i];
            r.dParams.clear();
            const int st = model.backprojectPoint(i, Vec2d(p[2 * i], p[2 * i + 1]), r, 0, 0);
            if (st != STATUS_OK)
                return st;
        }
        return STATUS_OK;
    }
    const int np = withParamJacobians ? model.numParams() : 0;
    for (int i = 0; i < n; ++i)
    {
        ViewRay& r = rays_[i];
        Matx<double, 6, 2> J;
        r.dParams.resize(6 * np);
        const int st = model.backprojectPoint(i, Vec2d(p[2 * i], p[2 * i + 1]), r, &J,
                                              r.dParams.empty() ? 0 : r.dParams.data());
        if (st != STATUS_OK)
            return st;
        r.Et = perpendicularBasis(r.v);
        r.P = r.Et * J.get_minor<3, 2>(0, 0);
        r.Q = r.Et * J.get_minor<3, 2>(3, 0);
    }
    return STATUS_OK;
}

CV_ALWAYS_INLINE int TriangulationProblem::midpoint(Vec3d& x) const
{
    ClosestPointToRays closest;
    for (int i = 0; i < numViews_; ++i)
        closest.add(rays_[i].c, rays_[i].v);
    return closest.solve(x) ? STATUS_OK : STATUS_PARALLEL_RAYS;
}

CV_ALWAYS_INLINE bool TriangulationProblem::diagonalReprojectionNormalEquations(const Vec3d& x, Matx33d& A, Vec3d& g,
                                                                                double& c) const
{
    CV_DbgAssert(diagonalReprojection());
    const int n = numViews_, ld = 2 * n + 1;
    const double* w = whiten_->ptr<double>();
    double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0, g0 = 0, g1 = 0, g2 = 0, cc = 0;
    for (int i = 0; i < n; ++i)
    {
        Vec2d proj;
        Matx23d dy;
        if (model_->projectPoint(i, x, proj, &dy) != STATUS_OK)
            return false;
        for (int a = 0; a < 2; ++a)
        {
            const double wa = w[(2 * i + a) * ld], ra = wa * (proj[a] - p_[2 * i + a]);
            const double j0 = wa * dy(a, 0), j1 = wa * dy(a, 1), j2 = wa * dy(a, 2);
            a00 += j0 * j0; a01 += j0 * j1; a02 += j0 * j2;
            a11 += j1 * j1; a12 += j1 * j2; a22 += j2 * j2;
            g0 += j0 * ra; g1 += j1 * ra; g2 += j2 * ra;
            cc += ra * ra;
        }
    }
    A = Matx33d(a00, a01, a02, a01, a11, a12, a02, a12, a22);
    g = Vec3d(g0, g1, g2);
    c = cc;
    return true;
}

CV_ALWAYS_INLINE bool TriangulationProblem::inFrontOfAllViews(const Vec3d& x) const
{
    for (int i = 0; i < numViews_; ++i)
        if (!(rays_[i].v.dot(x - rays_[i].c) > 0))
            return false;
    return true;
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_TRIANGULATION_PROBLEM_HPP
