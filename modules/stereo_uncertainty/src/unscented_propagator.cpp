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

//! lambda and the weights of eq. (12) for dimension m: the centre's, and the one of every other sigma point.
struct UnscentedWeights
{
    double lambda, mean0, cov0, other;
    double mean(int l) const { return l == 0 ? mean0 : other; }
    double cov(int l) const { return l == 0 ? cov0 : other; }
};

//! The weights for dimension m; throws when m + lambda <= 0.
UnscentedWeights unscentedWeights(const UnscentedPropagator::Params& p, int m)
{
    UnscentedWeights w;
    w.lambda = p.alpha * p.alpha * (m + p.kappa) - m;
    if (!(m + w.lambda > 0))
        CV_Error(Error::StsOutOfRange,
                 format("m + lambda = alpha^2 (m + kappa) must be positive, got %g (m = %d, alpha = %g, kappa = %g)",
                        m + w.lambda, m, p.alpha, p.kappa));
    w.other = 1.0 / (2 * (m + w.lambda));
    w.mean0 = w.lambda / (m + w.lambda);
    w.cov0 = w.mean0 + (1 - p.alpha * p.alpha + p.beta);
    return w;
}

/** Sigma point l of the random vector (p, kActive), m = mp + mk: the mean, +- scale times column j of the square
root (j < mp: of Sigma_p, Lp; else of the active Sigma_k, Lk), into p and kActive. */
void sigmaPoint(int l, double scale, const double* meanP, const Mat& Lp, const double* meanK, const Mat& Lk, double* p,
                double* kActive)
{
    const int mp = Lp.rows, mk = Lk.rows, m = mp + mk;
    std::copy(meanP, meanP + mp, p);
    std::copy(meanK, meanK + mk, kActive);
    if (l == 0)
        return;
    const int j = (l - 1) % m;
    const double sign = l <= m ? 1.0 : -1.0;
    if (j < mp)
        for (int a = 0; a < mp; ++a)
            p[a] += sign * scale * Lp.at<double>(a, j);
    else
        for (int a = 0; a < mk; ++a)
            kActive[a] += sign * scale * Lk.at<double>(a, j - mp);
}

/** Eq. (13)-(14): the weighted mean (q) and covariance (q x q, row-major) of the L mapped sigma points G (L x q,
row-major), in sigma-point order. A negative centre weight (lambda < 0, e.g. kappa < 0 with alpha = 1) can make
a variance negative: that is a status of its own (STATUS_NEGATIVE_VARIANCE), not a variance to clamp to 0 (a
silent sigma of 0). */
int weightedMoments(const double* G, int L, int q, const UnscentedWeights& w, double* mean, double* cov)
{
    std::fill(mean, mean + q, 0.0);
    std::fill(cov, cov + q * q, 0.0);
    for (int l = 0; l < L; ++l)
        for (int a = 0; a < q; ++a)
            mean[a] += w.mean(l) * G[l * q + a];
    AutoBuffer<double, 48> d(q);
    for (int l = 0; l < L; ++l)
    {
        for (int a = 0; a < q; ++a)
            d[a] = G[l * q + a] - mean[a];
        for (int a = 0; a < q; ++a)
            for (int b = 0; b <= a; ++b)
                cov[a * q + b] += w.cov(l) * (d[a] * d[b]);
    }
    for (int a = 0; a < q; ++a)
        for (int b = 0; b < a; ++b)
            cov[b * q + a] = cov[a * q + b];
    for (int i = 0; i < q; ++i)
        if (cov[i * q + i] < 0)
            return STATUS_NEGATIVE_VARIANCE;
    return STATUS_OK;
}

class UnscentedPropagatorImpl CV_FINAL : public UnscentedPropagator, public detail::SinglePointPropagation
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
        const UnscentedWeights w = unscentedWeights(params_, m);
        const Mat L = detail::squareRoot(S) * std::sqrt(m + w.lambda);
        points.create(2 * m + 1, m, CV_64F);
        Mat X = points.getMat();
        for (int l = 0; l < 2 * m + 1; ++l)
            X.row(l) = mu.t();
        for (int j = 0; j < m; ++j)
        {
            X.row(1 + j) += L.col(j).t();
            X.row(1 + m + j) -= L.col(j).t();
        }
        std::vector<double> wm(2 * m + 1), wc(2 * m + 1);
        for (int l = 0; l < 2 * m + 1; ++l)
        {
            wm[l] = w.mean(l);
            wc[l] = w.cov(l);
        }
        Mat(wm).copyTo(weightsMean);
        Mat(wc).copyTo(weightsCov);
    }

    /** One point without calibration error and with the triangulator's own Sigma_p (the usual call): the sigma
    points, their triangulations and the sums of estimate() in the same order and arithmetic (sigmaPoint(),
    weightedMoments()), so the same result bit for bit, without the PointSetProblem's Mats, on one thread (nine
    solves of a few microseconds: less than handing them to a second thread). */
    bool propagateSinglePoint(const Ptr<Triangulator>& triangulator, InputArray imagePoints, const InputErrors& errors,
                              InputArray truePoint, PointUncertainty& u) const CV_OVERRIDE
    {
        const detail::TriangulatorInternals t = detail::triangulatorInternals(*triangulator);
        if (!t.imagePointCov || !errors.paramCov.empty() || !errors.paramBias.empty() ||
            !detail::isTriangulatorCov(errors.imagePointCov, *t.imagePointCov))
            return false;
        const int m = t.imagePointCov->rows, L = 2 * m + 1;  // the 2N image coordinates are the random vector
        AutoBuffer<double, 4 * 16 + 3 * 33> buf(4 * m + 3 * L);
        double *pBar = buf.data(), *bias = pBar + m, *mean = bias + m, *p = mean + m, *G = p + m;
        Vec3d reference;
        if (!detail::readFiniteVector(imagePoints, m, pBar) ||
            (!truePoint.empty() && !detail::readFiniteVector(truePoint, 3, reference.val)))
            return false;
        if (errors.imagePointBias.empty())
            std::fill(bias, bias + m, 0.0);
        else if (!detail::readFiniteVector(errors.imagePointBias, m, bias))
            return false;
        for (int a = 0; a < m; ++a)
            mean[a] = pBar[a] + bias[a];  // as the general path's p-bar + E[p - p-bar]
        u.method = METHOD_UNSCENTED;
        Vec3d nominal;
        if ((u.status = triangulator->triangulatePoint(pBar, nominal)) != STATUS_OK)
            return true;
        const UnscentedWeights w = unscentedWeights(params_, m);
        const double scale = std::sqrt(m + w.lambda);
        const Mat none(0, 0, CV_64F);
        for (int l = 0; l < L; ++l)
        {
            sigmaPoint(l, scale, mean, *t.sqrtImagePointCov, 0, none, p, 0);
            Vec3d x;
            if ((u.status = triangulator->triangulatePoint(p, x)) != STATUS_OK)
                return true;
            std::copy(x.val, x.val + 3, G + 3 * l);
        }
        Vec3d mu;
        Matx33d cov;
        if ((u.status = weightedMoments(G, L, 3, w, mu.val, cov.val)) != STATUS_OK)
            return true;
        u.mean = mu;
        u.covariance = cov;
        u.bias = mu - (truePoint.empty() ? nominal : reference);
        return true;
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
        const UnscentedWeights w = unscentedWeights(params_, m);
        const double scale = std::sqrt(m + w.lambda);
        const int L = 2 * m + 1, q = g.dims();
        Mat G(L, q, CV_64F);
        std::vector<int> st(L, STATUS_OK);
        // One run of consecutive sigma points per thread, each on one model copy updated in place (a stripe per
        // sigma point would copy the model, and re-derive it in full, for each); the result of a sigma point
        // does not depend on the run it is in. The runs take the pairs +-j one after the other: the model then
        // moves one parameter from +j to -j instead of two (restoring one, moving the next), so fewer of its
        // parts (a view's rotation, distortion, a prism channel) are derived again.
        parallel_for_(Range(0, L), [&](const Range& r) {
            detail::PointSetProblem::CalibrationSample calibration(prob);
            AutoBuffer<double, 48> y(3 * prob.numPoints());
            AutoBuffer<double, 64> p(mp), kActive(mk);
            for (int i = r.start; i < r.end; ++i)
            {
                const int l = i == 0 ? 0 : (i - 1) % 2 == 0 ? 1 + (i - 1) / 2 : 1 + m + (i - 1) / 2;
                sigmaPoint(l, scale, prob.meanP().ptr<double>(), Lp, prob.meanKActive().ptr<double>(), Lk, p.data(),
                           kActive.data());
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
        e.mean.create(q, 1, CV_64F);
        e.covariance.create(q, q, CV_64F);
        e.status = weightedMoments(G.ptr<double>(), L, q, w, e.mean.ptr<double>(), e.covariance.ptr<double>());
    }

    Params params_;
};

}  // namespace

const detail::SinglePointPropagation* detail::unscentedSinglePointPropagation(const ErrorPropagator& propagator)
{
    // The class is final: comparing the type is the dynamic_cast for less (as singlePointPropagation()).
    if (typeid(propagator) == typeid(UnscentedPropagatorImpl))
        return &static_cast<const UnscentedPropagatorImpl&>(propagator);
    return 0;
}

Ptr<UnscentedPropagator> UnscentedPropagator::create(const UnscentedPropagator::Params& params)
{
    checkUnscentedParams(params);
    return makePtr<UnscentedPropagatorImpl>(params);
}

}  // namespace stereo_uncertainty
}  // namespace cv
