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

//! Phi = Rx^T r at x for image points p and a model: the half-gradient of the cost. False where undefined.
bool costGradient(const ImageFormationModel& model, int cost, const Mat& W, const double* p, const Vec3d& x,
                  Vec3d& phi)
{
    detail::TriangulationProblem tp;
    if (tp.init(model, cost, W, p) != STATUS_OK)
        return false;
    Mat r, Rx;
    if (!tp.residual(x, r, &Rx))
        return false;
    const Mat g = Rx.t() * r;
    phi = Vec3d(g.at<double>(0), g.at<double>(1), g.at<double>(2));
    return true;
}

}  // namespace

int detail::linearizePointSet(const detail::PointSetProblem& prob, Mat& A, Mat& B)
{
    const ImageFormationModel& model = prob.model();
    const int N = model.numViews(), M = prob.numPoints(), np = model.numParams();
    const bool hasK = prob.hasCalibrationError();
    const Mat &pBar = prob.imagePoints(), &nominal = prob.nominal(), &covK = prob.covK(), &biasK = prob.biasK();
    const int n2 = 2 * N, cost = prob.triangulator().getCost();
    const Mat W = detail::whitener(prob.triangulator().getImagePointCov());
    A = Mat::zeros(3 * M, n2 * M, CV_64F);
    B = hasK ? Mat::zeros(3 * M, np, CV_64F) : Mat();
    for (int j = 0; j < M; ++j)
    {
        const double* pj = pBar.ptr<double>() + n2 * j;
        const Vec3d x(nominal.at<double>(j, 0), nominal.at<double>(j, 1), nominal.at<double>(j, 2));
        detail::TriangulationProblem tp;
        int st = tp.init(model, cost, W, pj, hasK);
        if (st != STATUS_OK)
            return st;
        Mat r, Rx;
        if (!tp.residual(x, r, &Rx))
            return STATUS_NO_CONVERGENCE;
        Mat H, Phip, Phik;
        // A residual below 1e-8 (whitened, ~1e-8 sigma) makes the second-order terms of H and dPhi, which are
        // proportional to r, negligible: the Gauss-Newton form is then exact to that order.
        if (norm(r, NORM_INF) < 1e-8)
        {
            Mat Rp, Rk;
            if (!tp.inputJacobians(x, Rp, hasK ? &Rk : 0))
                return STATUS_NO_CONVERGENCE;
            H = Rx.t() * Rx;
            Phip = Rx.t() * Rp;
            if (hasK)
                Phik = Rx.t() * Rk;
        }
        else
        {
            // Non-zero residual: differentiate Phi (analytic) by central differences. With these steps the
            // result agrees with the analytic zero-residual path to ~2e-9 relative where both apply.
            H.create(3, 3, CV_64F);
            Phip.create(3, n2, CV_64F);
            const double hx = 1e-6 * (1 + norm(x));
            for (int a = 0; a < 3; ++a)
            {
                Vec3d xp = x, xm = x, gp, gm;
                xp[a] += hx;
                xm[a] -= hx;
                if (!costGradient(model, cost, W, pj, xp, gp) || !costGradient(model, cost, W, pj, xm, gm))
                    return STATUS_NO_CONVERGENCE;
                for (int b = 0; b < 3; ++b)
                    H.at<double>(b, a) = (gp[b] - gm[b]) / (2 * hx);
            }
            std::vector<double> pp(pj, pj + n2);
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
            if (hasK)
            {
                Phik = Mat::zeros(3, np, CV_64F);
                Mat k0;
                model.getParams(k0);
                // The perturbed models: one copy updated in place (the module's models), else withParams().
                const detail::InPlaceParams* inPlace = dynamic_cast<const detail::InPlaceParams*>(&model);
                Ptr<ImageFormationModel> work = inPlace ? inPlace->copyForUpdates() : Ptr<ImageFormationModel>();
                const auto modelAt = [&](const Mat& k) -> Ptr<ImageFormationModel> {
                    if (work && dynamic_cast<detail::InPlaceParams&>(*work).assignParams(k.ptr<double>()))
                        return work;
                    return model.withParams(k);  // throws for an invalid model, as before
                };
                for (int i = 0; i < np; ++i)
                {
                    if (covK.at<double>(i, i) == 0 && biasK.at<double>(i) == 0)
                        continue;  // this column multiplies nothing
                    const double hk = 1e-6 * std::max(1.0, std::abs(k0.at<double>(i)));
                    Mat kp = k0.clone(), km = k0.clone();
                    kp.at<double>(i) += hk;
                    km.at<double>(i) -= hk;
                    Vec3d gp, gm;
                    if (!costGradient(*modelAt(kp), cost, W, pj, x, gp) || !costGradient(*modelAt(km), cost, W, pj, x, gm))
                        return STATUS_NO_CONVERGENCE;
                    for (int b = 0; b < 3; ++b)
                        Phik.at<double>(b, i) = (gp[b] - gm[b]) / (2 * hk);
                }
            }
        }
        // H must be numerically positive definite: a pseudo-inverse of an (almost) singular H would give a
        // covariance that is wrong in the unresolved direction, with status ok. kMinRcond leaves ~4 of 16 digits.
        Mat w;
        SVD::compute(H, w, SVD::NO_UV);
        if (!(w.at<double>(2) > kMinRcond * w.at<double>(0)))
            return STATUS_ILL_CONDITIONED;
        Mat Hinv;
        if (invert(H, Hinv, DECOMP_CHOLESKY) == 0)
            return STATUS_ILL_CONDITIONED;  // not positive definite: x^ is no proper minimum of the cost
        Mat Aj = -Hinv * Phip;
        Aj.copyTo(A(Rect(n2 * j, 3 * j, n2, 3)));
        if (hasK)
        {
            Mat Bj = -Hinv * Phik;
            Bj.copyTo(B.rowRange(3 * j, 3 * j + 3));
        }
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
        Mat covY = A * prob.covP() * A.t();
        Mat shift = A * prob.biasP();
        if (prob.hasCalibrationError())
        {
            covY += B * prob.covK() * B.t();
            shift += B * prob.biasK();
        }
        const Mat y0 = prob.nominal().reshape(1, 3 * prob.numPoints());
        Mat g0, J;
        u.status = evaluateWithJacobian(g, y0, g0, J);
        if (u.status != STATUS_OK)
            return;
        u.mean = g0 + J * shift;
        const Mat cov = J * covY * J.t();
        u.covariance = 0.5 * (cov + cov.t());
    }
};

}  // namespace

Ptr<LinearizationPropagator> LinearizationPropagator::create() { return makePtr<LinearizationPropagatorImpl>(); }

}  // namespace stereo_uncertainty
}  // namespace cv
