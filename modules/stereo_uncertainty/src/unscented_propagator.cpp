// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The scaled unscented transform, eq. (12)-(14) of Gorevoy et al. 2018 (UnscentedPropagator in
// propagation.hpp): the symmetric 2m+1 sigma points of the random part of (p, k), each triangulated by the
// algorithm T and mapped through the function g of the points, then the weighted mean and covariance.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "point_set_problem.hpp"

namespace cv {
namespace stereo_uncertainty {

namespace {

void checkUnscentedParams(const UnscentedPropagator::Params& p)
{
    if (!(std::isfinite(p.alpha) && p.alpha > 0))
        CV_Error(Error::StsOutOfRange, format("params.alpha must be positive and finite, got %g", p.alpha));
    if (!std::isfinite(p.beta))
        CV_Error(Error::StsOutOfRange, format("params.beta must be finite, got %g", p.beta));
    if (!std::isfinite(p.kappa))
        CV_Error(Error::StsOutOfRange, format("params.kappa must be finite, got %g", p.kappa));
}

//! lambda and the weights of eq. (12) for dimension m; throws when m + lambda <= 0.
void unscentedWeights(const UnscentedPropagator::Params& p, int m, double& lambda, std::vector<double>& wm,
                      std::vector<double>& wc)
{
    lambda = p.alpha * p.alpha * (m + p.kappa) - m;
    if (!(m + lambda > 0))
        CV_Error(Error::StsOutOfRange,
                 format("m + lambda = alpha^2 (m + kappa) must be positive, got %g (m = %d, alpha = %g, kappa = %g)",
                        m + lambda, m, p.alpha, p.kappa));
    wm.assign(2 * m + 1, 1.0 / (2 * (m + lambda)));
    wc = wm;
    wm[0] = lambda / (m + lambda);
    wc[0] = wm[0] + (1 - p.alpha * p.alpha + p.beta);
}

class UnscentedPropagatorImpl CV_FINAL : public UnscentedPropagator
{
public:
    explicit UnscentedPropagatorImpl(const Params& p) : params_(p) {}
    int method() const CV_OVERRIDE { return METHOD_UNSCENTED; }
    Params getParams() const CV_OVERRIDE { return params_; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.UnscentedPropagator"; }

    void sigmaPoints(InputArray mean, InputArray cov, OutputArray points, OutputArray weightsMean,
                     OutputArray weightsCov) const CV_OVERRIDE
    {
        const Mat mu = detail::toColumnVector(mean, "mean");
        const int m = mu.rows;
        if (m < 1)
            CV_Error(Error::StsBadSize, "mean must have at least one component");
        const Mat S = detail::checkCovariance(cov, m, "cov", false);
        double lambda;
        std::vector<double> wm, wc;
        unscentedWeights(params_, m, lambda, wm, wc);
        const Mat L = detail::squareRoot(S) * std::sqrt(m + lambda);
        points.create(2 * m + 1, m, CV_64F);
        Mat X = points.getMat();
        for (int l = 0; l < 2 * m + 1; ++l)
            X.row(l) = mu.t();
        for (int j = 0; j < m; ++j)
        {
            X.row(1 + j) += L.col(j).t();
            X.row(1 + m + j) -= L.col(j).t();
        }
        Mat(wm).copyTo(weightsMean);
        Mat(wc).copyTo(weightsCov);
    }

    FunctionUncertainty propagateFunction(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                          const InputErrors& errors, const PointFunction& g,
                                          const PropagationOptions& options) const CV_OVERRIDE
    {
        detail::checkPropagationOptions(options);  // no samples: nothing else applies
        return detail::propagateFunctionWith(METHOD_UNSCENTED, triangulator, imagePoints, errors,
                                             [&](const detail::PointSetProblem& prob, FunctionUncertainty& u) {
                                                 estimate(prob, g, u);
                                             });
    }

private:
    void estimate(const detail::PointSetProblem& prob, const PointFunction& g, FunctionUncertainty& e) const
    {
        // The random vector: all image coordinates, and the calibration parameters of non-zero variance.
        const Mat& Lp = prob.sqrtCovP();
        const Mat& Lk = prob.sqrtCovKActive();
        const int mp = Lp.rows, mk = Lk.rows, m = mp + mk;
        double lambda;
        std::vector<double> wm, wc;
        unscentedWeights(params_, m, lambda, wm, wc);
        const double scale = std::sqrt(m + lambda);
        const int L = 2 * m + 1, q = g.dims();
        Mat G(L, q, CV_64F);
        std::vector<int> st(L, STATUS_OK);
        // One run of consecutive sigma points per thread, each on one model copy updated in place (a stripe per
        // sigma point would copy the model, and re-derive it in full, for each); the result of a sigma point
        // does not depend on the run it is in.
        parallel_for_(Range(0, L), [&](const Range& r) {
            detail::PointSetProblem::CalibrationSample calibration(prob);
            AutoBuffer<double, 48> y(3 * prob.numPoints());
            AutoBuffer<double, 64> p(mp), kActive(mk);
            for (int l = r.start; l < r.end; ++l)
            {
                // Sigma point l: the mean, +- scale times column j of the square root (j < mp: of Sigma_p).
                std::copy(prob.meanP().ptr<double>(), prob.meanP().ptr<double>() + mp, p.data());
                std::copy(prob.meanKActive().ptr<double>(), prob.meanKActive().ptr<double>() + mk, kActive.data());
                if (l > 0)
                {
                    const int j = (l - 1) % m;
                    const double sign = l <= m ? 1.0 : -1.0;
                    if (j < mp)
                        for (int a = 0; a < mp; ++a)
                            p[a] += sign * scale * Lp.at<double>(a, j);
                    else
                        for (int a = 0; a < mk; ++a)
                            kActive[a] += sign * scale * Lk.at<double>(a, j - mp);
                }
                st[l] = prob.evaluate(p.data(), kActive.data(), y.data(), calibration);
                if (st[l] == STATUS_OK)
                    st[l] = g.value(y.data(), G.ptr<double>(l));
            }
        }, std::max(1, getNumThreads()));
        for (int l = 0; l < L; ++l)
            if (st[l] != STATUS_OK)
            {
                e.status = st[l];
                return;
            }
        // Eq. (13)-(14): the weighted mean and covariance of the mapped sigma points.
        e.mean = Mat::zeros(q, 1, CV_64F);
        e.covariance = Mat::zeros(q, q, CV_64F);
        double* mean = e.mean.ptr<double>();
        for (int l = 0; l < L; ++l)
            for (int a = 0; a < q; ++a)
                mean[a] += wm[l] * G.at<double>(l, a);
        AutoBuffer<double, 48> d(q);
        for (int l = 0; l < L; ++l)
        {
            for (int a = 0; a < q; ++a)
                d[a] = G.at<double>(l, a) - mean[a];
            for (int a = 0; a < q; ++a)
                for (int b = 0; b <= a; ++b)
                    e.covariance.at<double>(a, b) += wc[l] * (d[a] * d[b]);
        }
        for (int a = 0; a < q; ++a)
            for (int b = 0; b < a; ++b)
                e.covariance.at<double>(b, a) = e.covariance.at<double>(a, b);
        // A negative centre weight (lambda < 0, e.g. kappa < 0 with alpha = 1) can make a variance negative: that
        // is a status of its own, not a variance to clamp to 0 (a silent sigma of 0).
        for (int i = 0; i < q; ++i)
            if (e.covariance.at<double>(i, i) < 0)
                e.status = STATUS_NEGATIVE_VARIANCE;
    }

    Params params_;
};

}  // namespace

Ptr<UnscentedPropagator> UnscentedPropagator::create(const UnscentedPropagator::Params& params)
{
    checkUnscentedParams(params);
    return makePtr<UnscentedPropagatorImpl>(params);
}

}  // namespace stereo_uncertainty
}  // namespace cv
