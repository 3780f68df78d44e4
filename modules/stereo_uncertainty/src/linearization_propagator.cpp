// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Linearization, eq. (8)-(10) of Gorevoy et al. 2018 (LinearizationPropagator in propagation.hpp): the
// Jacobians of the algorithm T by the implicit function theorem at the nominal estimate, then first-order
// propagation of the image and calibration errors through T and through the function g of the points.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "in_place_params.hpp"
#include "point_set_problem.hpp"
#include "ray_geometry.hpp"
#include "triangulation_problem.hpp"

namespace cv {
namespace stereo_uncertainty {

namespace {

//! The smallest reciprocal condition number of the normal matrix H accepted by linearize().
const double kMinRcond = 1e-12;

//! Phi = Rx^T r at x: the half-gradient of the cost, in fixed-size types. False where it is undefined.
bool costGradient(const detail::TriangulationProblem& tp, const Vec3d& x, Vec3d& phi)
{
    detail::NormalEquations eq;
    if (!detail::normalEquations(tp, x, eq))
        return false;
    phi = eq.g;
    return true;
}

//! The same for image points p and a model (the ray-distance cost's rays depend on both).
bool costGradient(const ImageFormationModel& model, int cost, const Mat& W, const double* p, const Vec3d& x,
                  Vec3d& phi)
{
    detail::TriangulationProblem tp;
    return tp.init(model, cost, W, p) == STATUS_OK && costGradient(tp, x, phi);
}

/* The small kernels below take their sizes at run time; each also has instantiations with the sizes of two views
(2N = 4) fixed at compile time, which the compiler unrolls: the same operations in the same order, so the same
values (a point's kernels are most of a linearization's own time at these sizes). kDyn: the size at run time. */
const int kDyn = 0;

template <int kN2, int kC>
void transposedProductT(const double* Rx, int n2_, const double* X, size_t ldx, int c_, double s, double* out)
{
    const int n2 = kN2 ? kN2 : n2_, c = kC ? kC : c_;
    if constexpr (kN2 && kC)
    {
        // The same sums in registers (out may not alias X): each entry in the same order.
        double acc[3][kC ? kC : 1] = {};
        for (int a = 0; a < n2; ++a)
        {
            const double* x = X + ldx * a;
            for (int b = 0; b < 3; ++b)
            {
                const double rab = s * Rx[3 * a + b];
                for (int k = 0; k < c; ++k)
                    acc[b][k] += rab * x[k];
            }
        }
        for (int b = 0; b < 3; ++b)
            std::copy(acc[b], acc[b] + c, out + c * b);
        return;
    }
    std::fill(out, out + 3 * c, 0.0);
    for (int a = 0; a < n2; ++a)
    {
        const double* x = X + ldx * a;
        for (int b = 0; b < 3; ++b)
        {
            const double rab = s * Rx[3 * a + b];
            double* o = out + c * b;
            for (int k = 0; k < c; ++k)
                o[k] += rab * x[k];
        }
    }
}

//! out = s Rx^T X: Rx 2N x 3 (row-major values), X 2N x c (row stride ldx); out 3 x c (row-major, zeroed here).
void transposedProduct(const double* Rx, int n2, const double* X, size_t ldx, int c, double s, double* out)
{
    if (n2 == 4 && c == 4)
        transposedProductT<4, 4>(Rx, n2, X, ldx, c, s, out);
    else if (n2 == 4 && c == 3)
        transposedProductT<4, 3>(Rx, n2, X, ldx, c, s, out);
    else
        transposedProductT<kDyn, kDyn>(Rx, n2, X, ldx, c, s, out);
}

//! The same into a new 3 x X.cols Mat.
Mat transposedProduct(const double* Rx, const Mat& X, double s)
{
    Mat out(3, X.cols, CV_64F);
    CV_Assert(X.isContinuous());
    transposedProduct(Rx, X.rows, X.ptr<double>(), X.cols, X.cols, s, out.ptr<double>());
    return out;
}

template <int kC>
void minusSolvedT(const Matx33d& Hinv, const double* X, int c_, double* dst, size_t ldd)
{
    const int c = kC ? kC : c_;
    for (int a = 0; a < 3; ++a)
    {
        double* d = dst + ldd * a;
        for (int k = 0; k < c; ++k)
            d[k] = -(Hinv(a, 0) * X[k] + Hinv(a, 1) * X[c + k] + Hinv(a, 2) * X[2 * c + k]);
    }
}

//! dst = -Hinv X for X 3 x c (row-major), into dst (3 x c, row stride ldd).
void minusSolved(const Matx33d& Hinv, const double* X, int c, double* dst, size_t ldd)
{
    if (c == 4)
        minusSolvedT<4>(Hinv, X, c, dst, ldd);
    else
        minusSolvedT<kDyn>(Hinv, X, c, dst, ldd);
}

/** H^-1 of the Hessian of the cost at an estimate, or a #Status: H must be positive definite (else x^ is no
proper minimum of the cost) and numerically so: a pseudo-inverse of an almost singular H would give a
covariance that is wrong in the unresolved direction, with status ok; kMinRcond (of the extreme singular
values) leaves ~4 of 16 digits. Definiteness by the leading principal minors of the symmetric part (Matx::inv's
DECOMP_CHOLESKY is, for 3x3, the adjugate over the determinant: it only fails for det = 0); the singular values
of a symmetric H are its eigenvalues, computed in closed form, else by an SVD (a numerically differentiated H
is symmetric only to its differences' error). */
int invertHessian(const Matx33d& H, Matx33d& Hinv)
{
    const Matx33d S = 0.5 * (H + H.t());
    if (!(S(0, 0) > 0 && S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0) > 0 && determinant(S) > 0))
        return STATUS_ILL_CONDITIONED;
    // The usual, clearly conditioned H first: for a positive definite H, l_max <= tr and
    // l_min = det / (l_mid l_max) >= det / tr^2, so cond <= tr^3 / det (a factor ~1e4 inside the limit decides
    // only where the bound's own rounding cannot matter); otherwise the extreme singular values decide.
    const double tr = trace(S);
    if (!(S == H && tr * tr * tr < 1e-4 / kMinRcond * determinant(S)))
    {
        double largest, smallest;
        if (S == H)
            detail::ClosestPointToRays::extremeEigenvalues(H, largest, smallest);
        else
        {
            const Eigen::Vector3d w = Eigen::JacobiSVD<Eigen::Matrix3d>(Eigen::Matrix3d(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(H.val))).singularValues();
            largest = w[0];
            smallest = w[2];
        }
        if (!(smallest > kMinRcond * largest))
            return STATUS_ILL_CONDITIONED;
    }
    bool invertible = false;
    Hinv = H.inv(DECOMP_CHOLESKY, &invertible);
    return invertible ? STATUS_OK : STATUS_ILL_CONDITIONED;
}

/** What the implicit function theorem needs of one point at its estimate x: H = dPhi/dx and dPhi/dp (3 x 2N,
row-major, into Phip) of Phi = Rx^T r, with tp set up for p (init()) and r, Rx at x left in rv, Rxv.
zeroResidual: the Gauss-Newton form was exact (the caller's dPhi/dk then is too). A #Status. */
int pointDerivatives(const ImageFormationModel& model, const detail::ProjectionHessian* second, int cost,
                     const Mat& W, const double* p, const Vec3d& x, bool withK, detail::TriangulationProblem& tp, double* rv, double* Rxv, Matx33d& H,
                     double* Phip, bool& zeroResidual)
{
    const int n2 = 2 * model.numViews();
    // The reprojection cost needs no rays here: its residual and dr/dk only project (and p back-projected
    // in the nominal triangulation).
    int st = tp.init(model, cost, W, p, withK, cost != COST_REPROJECTION);
    if (st != STATUS_OK)
        return st;
    const int analytic = tp.hessian(x, second, rv, Rxv, H);
    if (analytic == 0 || (analytic < 0 && !tp.residual(x, rv, Rxv)))
        return STATUS_NO_CONVERGENCE;
    double rmax = 0;
    for (int a = 0; a < n2; ++a)
        rmax = std::max(rmax, std::abs(rv[a]));
    // A residual below 1e-8 (whitened, ~1e-8 sigma) makes the second-order terms of H and dPhi, which are
    // proportional to r, negligible: the Gauss-Newton form is then exact to that order.
    zeroResidual = rmax < 1e-8;
    if (zeroResidual)
    {
        Matx33d A;
        transposedProduct(Rxv, n2, Rxv, 3, 3, 1.0, A.val);
        H = A;
        // dr/dp = -W (reprojection) or W (ray distance) at a zero residual (TriangulationProblem::inputJacobians)
        transposedProduct(Rxv, n2, W.ptr<double>(), W.cols, n2, cost == COST_REPROJECTION ? -1.0 : 1.0, Phip);
        return STATUS_OK;
    }
    if (analytic < 0)
    {
        // No closed-form second derivatives of this model's projection: differentiate Phi (analytic) by central
        // differences. With these steps the result agrees with the closed form to ~2e-9 relative.
        const double hx = 1e-6 * (1 + norm(x));
        for (int a = 0; a < 3; ++a)
        {
            Vec3d xp = x, xm = x, gp, gm;
            xp[a] += hx;
            xm[a] -= hx;
            if (!costGradient(tp, xp, gp) || !costGradient(tp, xm, gm))
                return STATUS_NO_CONVERGENCE;
            for (int b = 0; b < 3; ++b)
                H(b, a) = (gp[b] - gm[b]) / (2 * hx);
        }
    }
    if (cost == COST_REPROJECTION)
    {
        // Phi = Rx^T W (p^(x) - p) with Rx = W dp^/dx independent of p: Phi is linear in p and
        // dPhi/dp = -Rx^T W exactly (its central difference up to rounding).
        transposedProduct(Rxv, n2, W.ptr<double>(), W.cols, n2, -1.0, Phip);
        return STATUS_OK;
    }
    // The rays, and so Phi, depend on p non-linearly (through the back-projection's second derivatives, which
    // the models do not provide): central differences.
    AutoBuffer<double, 8> pp(n2);
    std::copy(p, p + n2, pp.data());
    const double hp = 1e-4;  // px
    for (int c = 0; c < n2; ++c)
    {
        Vec3d gp, gm;
        pp[c] = p[c] + hp;
        const bool okp = costGradient(model, cost, W, pp.data(), x, gp);
        pp[c] = p[c] - hp;
        const bool okm = costGradient(model, cost, W, pp.data(), x, gm);
        pp[c] = p[c];
        if (!okp || !okm)
            return STATUS_NO_CONVERGENCE;
        for (int b = 0; b < 3; ++b)
            Phip[n2 * b + c] = (gp[b] - gm[b]) / (2 * hp);
    }
    return STATUS_OK;
}

}  // namespace

int detail::linearizePoint(const ImageFormationModel& model, const ProjectionHessian* second, int cost, const Mat& W,
                           const double* p, const Vec3d& x, double* A)
{
    const int n2 = 2 * model.numViews();
    AutoBuffer<double, 8 * 8> buf(7 * n2);
    double *rv = buf.data(), *Rxv = rv + n2, *Phip = Rxv + 3 * n2;
    detail::TriangulationProblem tp;
    Matx33d H, Hinv;
    bool zeroResidual = false;
    int st = pointDerivatives(model, second, cost, W, p, x, false, tp, rv, Rxv, H, Phip, zeroResidual);
    if (st == STATUS_OK && (st = invertHessian(H, Hinv)) == STATUS_OK)
        minusSolved(Hinv, Phip, n2, A, n2);
    return st;
}

int detail::linearizePointSet(const detail::PointSetProblem& prob, Mat& A, Mat& B)
{
    const ImageFormationModel& model = prob.model();
    const int N = model.numViews(), M = prob.numPoints(), np = model.numParams();
    const bool hasK = prob.hasCalibrationError();
    const Mat &pBar = prob.imagePoints(), &nominal = prob.nominal(), &covK = prob.covK(), &biasK = prob.biasK();
    const int n2 = 2 * N, cost = prob.triangulator().getCost();
    const Mat& W = prob.whitener();
    A = Mat::zeros(3 * M, n2 * M, CV_64F);
    B = hasK ? Mat::zeros(3 * M, np, CV_64F) : Mat();
    AutoBuffer<double, 8 * 8> buf(7 * n2);
    double *rv = buf.data(), *Rxv = rv + n2, *Phip = Rxv + 3 * n2;
    // The perturbed models of the calibration derivatives: one copy updated in place (the module's models),
    // else withParams(); built on first use.
    const detail::InPlaceParams* inPlace = dynamic_cast<const detail::InPlaceParams*>(&model);
    const detail::ProjectionHessian* second = dynamic_cast<const detail::ProjectionHessian*>(&model);
    Ptr<ImageFormationModel> work;
    Mat k0;
    for (int j = 0; j < M; ++j)
    {
        const double* pj = pBar.ptr<double>() + n2 * j;
        const Vec3d x(nominal.at<double>(j, 0), nominal.at<double>(j, 1), nominal.at<double>(j, 2));
        detail::TriangulationProblem tp;
        Matx33d H;
        bool zeroResidual = false;
        int st = pointDerivatives(model, second, cost, W, pj, x, hasK, tp, rv, Rxv, H, Phip, zeroResidual);
        if (st != STATUS_OK)
            return st;
        Mat Phik;
        if (hasK && zeroResidual)
        {
            Mat Rp, Rk;
            if (!tp.inputJacobians(x, Rp, &Rk))
                return STATUS_NO_CONVERGENCE;
            Phik = transposedProduct(Rxv, Rk, 1.0);
        }
        else if (hasK)
        {
            Phik = Mat::zeros(3, np, CV_64F);
            if (k0.empty())
            {
                model.getParams(k0);
                if (inPlace)
                    work = inPlace->copyForUpdates();
            }
            AutoBuffer<double, 64> kbuf(np);
            std::copy(k0.ptr<double>(), k0.ptr<double>() + np, kbuf.data());
            Ptr<ImageFormationModel> rebuilt;
            detail::InPlaceParams* workParams = dynamic_cast<detail::InPlaceParams*>(work.get());
            const auto modelAt = [&]() -> const ImageFormationModel& {
                if (workParams && workParams->assignParams(kbuf.data()))
                    return *work;
                rebuilt = model.withParams(Mat(np, 1, CV_64F, kbuf.data()));  // throws for an invalid model, as before
                return *rebuilt;
            };
            // The gradient at the perturbed model: the reprojection cost's rays do not enter it, so the
            // problem only changes its model; the ray-distance cost back-projects again.
            const auto gradientAt = [&](const ImageFormationModel& mk, Vec3d& g) {
                if (cost != COST_REPROJECTION)
                    return costGradient(mk, cost, W, pj, x, g);
                tp.rebindReprojectionModel(mk);
                const bool ok = costGradient(tp, x, g);
                tp.rebindReprojectionModel(model);
                return ok;
            };
            for (int i = 0; i < np; ++i)
            {
                if (covK.at<double>(i, i) == 0 && biasK.at<double>(i) == 0)
                    continue;  // this column multiplies nothing
                const double ki = k0.at<double>(i), hk = 1e-6 * std::max(1.0, std::abs(ki));
                Vec3d gp, gm;
                kbuf[i] = ki + hk;
                const bool okp = gradientAt(modelAt(), gp);
                kbuf[i] = ki - hk;
                const bool okm = okp && gradientAt(modelAt(), gm);
                kbuf[i] = ki;
                if (!okp || !okm)
                    return STATUS_NO_CONVERGENCE;
                for (int b = 0; b < 3; ++b)
                    Phik.at<double>(b, i) = (gp[b] - gm[b]) / (2 * hk);
            }
        }
        Matx33d Hinv;
        if ((st = invertHessian(H, Hinv)) != STATUS_OK)
            return st;
        minusSolved(Hinv, Phip, n2, A.ptr<double>(3 * j) + n2 * j, A.step1());
        if (hasK)
            minusSolved(Hinv, Phik.ptr<double>(), np, B.ptr<double>(3 * j), B.step1());
    }
    return STATUS_OK;
}

namespace {

//! g and dg/dy at y (3M values); the status of g (STATUS_OK where it is defined).
int evaluateWithJacobian(const PointFunction& g, const Mat& y, Mat& value, Mat& J)
{
    value.create(g.dims(), 1, CV_64F);
    J.create(g.dims(), (int)y.total(), CV_64F);
    const int st = g.value(y.ptr<double>(), value.ptr<double>());
    return st != STATUS_OK ? st : g.jacobian(y.ptr<double>(), J.ptr<double>());
}

/** C = A B (A ar x ac, B ac x bc; row strides lda, ldb, ldc) for the propagator's small matrices (a few rows:
the per-call overhead of cv::gemm and of MatExpr is most of their time there); the same sums as A * B, in the
same order, skipping A's zeros (A is block-diagonal for several points). */
template <int kAc, int kBc>
void productIntoT(const double* A, size_t lda, int ar, int ac_, const double* B, size_t ldb, int bc_, double* C,
                  size_t ldc)
{
    const int ac = kAc ? kAc : ac_, bc = kBc ? kBc : bc_;
    if constexpr (kAc && kBc)
    {
        // The same sums in registers (C aliases neither A nor B): each entry in the same order.
        for (int i = 0; i < ar; ++i)
        {
            const double* a = A + lda * i;
            double acc[kBc ? kBc : 1] = {};
            for (int k = 0; k < ac; ++k)
            {
                if (a[k] == 0)
                    continue;
                const double* b = B + ldb * k;
                for (int j = 0; j < bc; ++j)
                    acc[j] += a[k] * b[j];
            }
            std::copy(acc, acc + bc, C + ldc * i);
        }
        return;
    }
    for (int i = 0; i < ar; ++i)
    {
        const double* a = A + lda * i;
        double* c = C + ldc * i;
        std::fill(c, c + bc, 0.0);
        for (int k = 0; k < ac; ++k)
        {
            if (a[k] == 0)
                continue;
            const double* b = B + ldb * k;
            for (int j = 0; j < bc; ++j)
                c[j] += a[k] * b[j];
        }
    }
}

void productInto(const double* A, size_t lda, int ar, int ac, const double* B, size_t ldb, int bc, double* C,
                 size_t ldc)
{
    if (ac == 4 && bc == 4)
        productIntoT<4, 4>(A, lda, ar, ac, B, ldb, bc, C, ldc);
    else if (ac == 4 && bc == 1)
        productIntoT<4, 1>(A, lda, ar, ac, B, ldb, bc, C, ldc);
    else
        productIntoT<kDyn, kDyn>(A, lda, ar, ac, B, ldb, bc, C, ldc);
}

/** C = A S A^T (ar x ar, row stride ldc), symmetrized: 0.5 (C + C^T) of C = (A S) A^T; T is ar x ac scratch. */
template <int kAc>
void sandwichIntoT(const double* A, size_t lda, int ar, int ac_, const double* S, size_t lds, double* T, double* C,
                   size_t ldc)
{
    const int ac = kAc ? kAc : ac_;
    productIntoT<kAc, kAc>(A, lda, ar, ac, S, lds, ac, T, ac);
    for (int i = 0; i < ar; ++i)
        for (int j = 0; j < ar; ++j)
        {
            const double *t = T + ac * i, *a = A + lda * j;
            double acc = 0;
            for (int k = 0; k < ac; ++k)
                acc += t[k] * a[k];
            C[ldc * i + j] = acc;
        }
    for (int i = 0; i < ar; ++i)
        for (int j = 0; j < i; ++j)
            C[ldc * i + j] = C[ldc * j + i] = 0.5 * (C[ldc * i + j] + C[ldc * j + i]);
}

void sandwichInto(const double* A, size_t lda, int ar, int ac, const double* S, size_t lds, double* T, double* C,
                  size_t ldc)
{
    if (ac == 4)
        sandwichIntoT<4>(A, lda, ar, ac, S, lds, T, C, ldc);
    else
        sandwichIntoT<kDyn>(A, lda, ar, ac, S, lds, T, C, ldc);
}

Mat product(const Mat& A, const Mat& B)
{
    CV_DbgAssert(A.cols == B.rows && A.type() == CV_64F && B.type() == CV_64F);
    Mat C(A.rows, B.cols, CV_64F);
    productInto(A.ptr<double>(), A.step1(), A.rows, A.cols, B.ptr<double>(), B.step1(), B.cols, C.ptr<double>(),
                C.step1());
    return C;
}

Mat sandwich(const Mat& A, const Mat& S)
{
    CV_DbgAssert(A.cols == S.rows && S.cols == S.rows && A.type() == CV_64F && S.type() == CV_64F);
    Mat C(A.rows, A.rows, CV_64F);
    AutoBuffer<double, 64> T((size_t)A.rows * A.cols);
    sandwichInto(A.ptr<double>(), A.step1(), A.rows, A.cols, S.ptr<double>(), S.step1(), T.data(), C.ptr<double>(),
                 C.step1());
    return C;
}

using detail::isTriangulatorCov;  // in point_set_problem.cpp, shared with the UT's direct path
using detail::readFiniteVector;

// ---- linearization ------------------------------------------------------------------------------------

class LinearizationPropagatorImpl CV_FINAL : public LinearizationPropagator, public detail::SinglePointPropagation
{
public:
    /** One point without calibration error and with the triangulator's own Sigma_p (the usual call): the same
    arithmetic as propagateFunction() through estimate() (linearizePoint() is linearizePointSet()'s, the
    sandwich and the sums are the same kernels), so the same result bit for bit, on the caller's buffers. */
    bool propagateSinglePoint(const Ptr<Triangulator>& triangulator, InputArray imagePoints, const InputErrors& errors,
                              InputArray truePoint, PointUncertainty& u) const CV_OVERRIDE
    {
        const detail::TriangulatorInternals t = detail::triangulatorInternals(*triangulator);
        if (!t.imagePointCov || !errors.paramCov.empty() || !errors.paramBias.empty() ||
            !isTriangulatorCov(errors.imagePointCov, *t.imagePointCov))
            return false;
        const ImageFormationModel& model = *t.model;
        const int n2 = 2 * model.numViews();
        AutoBuffer<double, 8 * 8> buf(6 * n2);
        double *p = buf.data(), *bias = p + n2, *A = bias + n2, *T = A + 3 * n2;
        Vec3d reference;
        if (!readFiniteVector(imagePoints, n2, p) || (!truePoint.empty() && !readFiniteVector(truePoint, 3, reference.val)))
            return false;
        if (errors.imagePointBias.empty())
            std::fill(bias, bias + n2, 0.0);
        else if (!readFiniteVector(errors.imagePointBias, n2, bias))
            return false;
        u.method = METHOD_LINEARIZATION;
        Vec3d x;
        if ((u.status = triangulator->triangulatePoint(p, x)) != STATUS_OK ||
            (u.status = detail::linearizePoint(model, t.secondDerivatives, triangulator->getCost(), *t.whiten, p, x,
                                               A)) != STATUS_OK)
            return true;
        Vec3d shift;
        sandwichInto(A, n2, 3, n2, t.imagePointCov->ptr<double>(), t.imagePointCov->step1(), T, u.covariance.val, 3);
        productInto(A, n2, 3, n2, bias, 1, 1, shift.val, 1);
        u.mean = shift + x;
        u.bias = u.mean - (truePoint.empty() ? x : reference);
        return true;
    }

    int method() const CV_OVERRIDE { return METHOD_LINEARIZATION; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.LinearizationPropagator"; }

    FunctionUncertainty propagateFunction(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                          const InputErrors& errors, const PointFunction& g,
                                          const PropagationOptions& options) const CV_OVERRIDE
    {
        detail::checkPropagationOptions(options);  // no samples: nothing else applies
        return detail::propagateFunctionWith(METHOD_LINEARIZATION, triangulator, imagePoints, errors,
                                             [&](const detail::PointSetProblem& prob, FunctionUncertainty& u) {
                                                 estimate(prob, g, u);
                                             });
    }

private:
    static void estimate(const detail::PointSetProblem& prob, const PointFunction& g, FunctionUncertainty& u)
    {
        Mat A, B;
        u.status = detail::linearizePointSet(prob, A, B);
        if (u.status != STATUS_OK)
            return;
        // Eq. (8)-(10) for the stacked points, then eq. (11) through g: first order throughout.
        Mat covY = sandwich(A, prob.covP());
        Mat shift = product(A, prob.biasP());
        if (prob.hasCalibrationError())
        {
            covY += sandwich(B, prob.covK());
            shift += product(B, prob.biasK());
        }
        const Mat y0 = prob.nominal().reshape(1, 3 * prob.numPoints());
        Mat g0, J;
        u.status = evaluateWithJacobian(g, y0, g0, J);
        if (u.status != STATUS_OK)
            return;
        u.mean = product(J, shift);
        u.mean += g0;
        u.covariance = sandwich(J, covY);
    }
};

}  // namespace

Ptr<LinearizationPropagator> LinearizationPropagator::create() { return makePtr<LinearizationPropagatorImpl>(); }

const detail::SinglePointPropagation* detail::singlePointPropagation(const ErrorPropagator& propagator)
{
    // The class is final: comparing the type is the dynamic_cast (a cross-cast, ~10^3 instructions) for less.
    if (typeid(propagator) == typeid(LinearizationPropagatorImpl))
        return &static_cast<const LinearizationPropagatorImpl&>(propagator);
    return 0;
}

}  // namespace stereo_uncertainty
}  // namespace cv
