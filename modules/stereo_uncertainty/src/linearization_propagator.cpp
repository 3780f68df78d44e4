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

//! s Rx^T X: Rx 2N x 3 (row-major values), X 2N x c CV_64F; out 3 x c.
Mat transposedProduct(const double* Rx, const Mat& X, double s)
{
    Mat out = Mat::zeros(3, X.cols, CV_64F);
    for (int a = 0; a < X.rows; ++a)
    {
        const double* x = X.ptr<double>(a);
        for (int b = 0; b < 3; ++b)
        {
            const double rab = s * Rx[3 * a + b];
            double* o = out.ptr<double>(b);
            for (int c = 0; c < X.cols; ++c)
                o[c] += rab * x[c];
        }
    }
    return out;
}

//! dst = -Hinv X for X 3 x c, into dst (3 x c, a view of A or B).
void minusSolved(const Matx33d& Hinv, const Mat& X, Mat dst)
{
    for (int a = 0; a < 3; ++a)
    {
        double* d = dst.ptr<double>(a);
        for (int c = 0; c < X.cols; ++c)
            d[c] = -(Hinv(a, 0) * X.at<double>(0, c) + Hinv(a, 1) * X.at<double>(1, c) + Hinv(a, 2) * X.at<double>(2, c));
    }
}

}  // namespace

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
    AutoBuffer<double, 4 * 2 * 4> buf(4 * n2);
    double *rv = buf.data(), *Rxv = rv + n2;
    // The perturbed models of the calibration derivatives: one copy updated in place (the module's models),
    // else withParams(); built on first use.
    const detail::InPlaceParams* inPlace = dynamic_cast<const detail::InPlaceParams*>(&model);
    Ptr<ImageFormationModel> work;
    Mat k0;
    for (int j = 0; j < M; ++j)
    {
        const double* pj = pBar.ptr<double>() + n2 * j;
        const Vec3d x(nominal.at<double>(j, 0), nominal.at<double>(j, 1), nominal.at<double>(j, 2));
        detail::TriangulationProblem tp;
        int st = tp.init(model, cost, W, pj, hasK);
        if (st != STATUS_OK)
            return st;
        if (!tp.residual(x, rv, Rxv))
            return STATUS_NO_CONVERGENCE;
        const Mat r(n2, 1, CV_64F, rv), Rx(n2, 3, CV_64F, Rxv);
        Matx33d H;
        Mat Phip, Phik;
        // A residual below 1e-8 (whitened, ~1e-8 sigma) makes the second-order terms of H and dPhi, which are
        // proportional to r, negligible: the Gauss-Newton form is then exact to that order.
        if (norm(r, NORM_INF) < 1e-8)
        {
            Mat Rp, Rk;
            if (!tp.inputJacobians(x, Rp, hasK ? &Rk : 0))
                return STATUS_NO_CONVERGENCE;
            H = Matx33d(transposedProduct(Rxv, Rx, 1.0).ptr<double>());
            Phip = transposedProduct(Rxv, Rp, 1.0);
            if (hasK)
                Phik = transposedProduct(Rxv, Rk, 1.0);
        }
        else
        {
            // Non-zero residual: differentiate Phi (analytic) by central differences. With these steps the
            // result agrees with the analytic zero-residual path to ~2e-9 relative where both apply.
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
            if (cost == COST_REPROJECTION)
            {
                // Phi = Rx^T W (p^(x) - p) with Rx = W dp^/dx independent of p: Phi is linear in p and
                // dPhi/dp = -Rx^T W exactly (its central difference up to rounding).
                Phip = transposedProduct(Rxv, W, -1.0);
            }
            else
            {
                // The rays, and so Phi, depend on p non-linearly: central differences.
                Phip.create(3, n2, CV_64F);
                AutoBuffer<double, 8> pp(n2);
                std::copy(pj, pj + n2, pp.data());
                const double hp = 1e-4;  // px
                for (int c = 0; c < n2; ++c)
                {
                    Vec3d gp, gm;
                    pp[c] = pj[c] + hp;
                    const bool okp = costGradient(model, cost, W, pp.data(), x, gp);
                    pp[c] = pj[c] - hp;
                    const bool okm = costGradient(model, cost, W, pp.data(), x, gm);
                    pp[c] = pj[c];
                    if (!okp || !okm)
                        return STATUS_NO_CONVERGENCE;
                    for (int b = 0; b < 3; ++b)
                        Phip.at<double>(b, c) = (gp[b] - gm[b]) / (2 * hp);
                }
            }
            if (hasK)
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
        }
        // H must be numerically positive definite: a pseudo-inverse of an (almost) singular H would give a
        // covariance that is wrong in the unresolved direction, with status ok. kMinRcond leaves ~4 of 16 digits.
        const Eigen::Vector3d w = Eigen::JacobiSVD<Eigen::Matrix3d>(Eigen::Matrix3d(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(H.val))).singularValues();
        if (!(w[2] > kMinRcond * w[0]))
            return STATUS_ILL_CONDITIONED;
        bool definite = false;
        const Matx33d Hinv = H.inv(DECOMP_CHOLESKY, &definite);
        if (!definite)
            return STATUS_ILL_CONDITIONED;  // not positive definite: x^ is no proper minimum of the cost
        minusSolved(Hinv, Phip, A(Rect(n2 * j, 3 * j, n2, 3)));
        if (hasK)
            minusSolved(Hinv, Phik, B.rowRange(3 * j, 3 * j + 3));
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

/** A B for the propagator's small matrices (a few rows: the per-call overhead of cv::gemm and of MatExpr is
most of their time there); the same sums as A * B, in the same order. */
Mat product(const Mat& A, const Mat& B)
{
    CV_DbgAssert(A.cols == B.rows && A.type() == CV_64F && B.type() == CV_64F);
    Mat C(A.rows, B.cols, CV_64F);
    for (int i = 0; i < A.rows; ++i)
    {
        const double* a = A.ptr<double>(i);
        double* c = C.ptr<double>(i);
        std::fill(c, c + B.cols, 0.0);
        for (int k = 0; k < A.cols; ++k)
        {
            if (a[k] == 0)
                continue;  // A is block-diagonal for several points
            const double* b = B.ptr<double>(k);
            for (int j = 0; j < B.cols; ++j)
                c[j] += a[k] * b[j];
        }
    }
    return C;
}

//! A S A^T, symmetrized: 0.5 (C + C^T) of C = (A S) A^T.
Mat sandwich(const Mat& A, const Mat& S)
{
    const Mat T = product(A, S);
    Mat C(A.rows, A.rows, CV_64F);
    for (int i = 0; i < A.rows; ++i)
        for (int j = 0; j < A.rows; ++j)
        {
            const double *t = T.ptr<double>(i), *a = A.ptr<double>(j);
            double acc = 0;
            for (int k = 0; k < A.cols; ++k)
                acc += t[k] * a[k];
            C.at<double>(i, j) = acc;
        }
    for (int i = 0; i < A.rows; ++i)
        for (int j = 0; j < i; ++j)
            C.at<double>(i, j) = C.at<double>(j, i) = 0.5 * (C.at<double>(i, j) + C.at<double>(j, i));
    return C;
}

// ---- linearization ------------------------------------------------------------------------------------

class LinearizationPropagatorImpl CV_FINAL : public LinearizationPropagator
{
public:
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

}  // namespace stereo_uncertainty
}  // namespace cv
