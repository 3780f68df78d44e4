// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The error estimation methods of section 2 of Gorevoy et al. 2018 for M points measured together:
// linearization (eq. 8-10), the unscented transform (eq. 12-13) and Monte Carlo.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "propagation_problem.hpp"
#include "triangulation_problem.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

namespace cv {
namespace stereo_uncertainty {

// ---- distribution helpers -----------------------------------------------------------------------------

double chiSquaredQuantile(double probability, int dof)
{
    if (!(probability > 0 && probability < 1))
        CV_Error(Error::StsOutOfRange, format("probability must be in (0, 1), got %g", probability));
    if (dof < 1)
        CV_Error(Error::StsOutOfRange, format("dof must be >= 1, got %d", dof));
    return boost::math::quantile(boost::math::chi_squared_distribution<double>((double)dof), probability);
}

double normalQuantile(double probability)
{
    if (!(probability > 0 && probability < 1))
        CV_Error(Error::StsOutOfRange, format("probability must be in (0, 1), got %g", probability));
    return boost::math::quantile(boost::math::normal_distribution<double>(), probability);
}

// ---- result types -------------------------------------------------------------------------------------

Vec3d PointUncertainty::sigma() const
{
    return Vec3d(std::sqrt(std::max(0.0, covariance(0, 0))), std::sqrt(std::max(0.0, covariance(1, 1))),
                 std::sqrt(std::max(0.0, covariance(2, 2))));
}

ConfidenceEllipsoid PointUncertainty::ellipsoid(double probability) const
{
    const double q = chiSquaredQuantile(probability, 3);
    Mat values, vectors;
    eigen(Mat(covariance), values, vectors);  // descending eigenvalues, eigenvectors as rows
    ConfidenceEllipsoid e;
    e.center = mean;
    e.probability = probability;
    for (int i = 0; i < 3; ++i)
    {
        e.semiAxes[i] = std::sqrt(std::max(0.0, values.at<double>(i)) * q);
        for (int a = 0; a < 3; ++a)
            e.axes(a, i) = vectors.at<double>(i, a);
    }
    return e;
}

PointUncertainty PointSetUncertainty::point(int j) const
{
    PointUncertainty u;
    u.status = status;
    u.method = method;
    if (status != STATUS_OK)
        return u;
    CV_CheckGE(j, 0, "j must be a point index");
    CV_CheckLT(j, mean.rows, "j must be a point index");
    for (int a = 0; a < 3; ++a)
    {
        u.mean[a] = mean.at<double>(j, a);
        u.bias[a] = bias.at<double>(j, a);
        for (int b = 0; b < 3; ++b)
            u.covariance(a, b) = covariance.at<double>(3 * j + a, 3 * j + b);
    }
    return u;
}

// ---- shared entry points ------------------------------------------------------------------------------

PointUncertainty ErrorPropagator::propagatePoint(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                                 const InputErrors& errors, InputArray truePoint) const
{
    if (!triangulator)
        CV_Error(Error::StsNullPtr, "triangulator must not be null");
    const Mat p = detail::toColumnVector(imagePoints, "imagePoints");
    Mat tp;
    if (!truePoint.empty())
        tp = detail::toColumnVector(truePoint, "truePoint").reshape(1, 1);
    const PointSetUncertainty set = propagatePoints(triangulator, p.reshape(1, 1), errors, tp);
    PointUncertainty u = set.point(0);
    u.monteCarlo = set.monteCarlo;
    return u;
}

void ErrorPropagator::propagateBatch(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                     const InputErrors& errors, OutputArray means, OutputArray covariances,
                                     OutputArray biases, OutputArray status) const
{
    if (!triangulator)
        CV_Error(Error::StsNullPtr, "triangulator must not be null");
    const int n2 = 2 * triangulator->getModel()->numViews();
    const Mat P = detail::toPointMatrix(imagePoints, n2, "imagePoints");
    const int K = P.rows;
    // Validate the errors once, on the first point's shape, so a bad argument throws instead of failing every row.
    if (K > 0)
        detail::PointSetProblem::validate(*triangulator, 1, errors);
    means.create(K, 3, CV_64F);
    covariances.create(K, 9, CV_64F);
    Mat Mn = means.getMat(), C = covariances.getMat(), B, S;
    if (biases.needed()) { biases.create(K, 3, CV_64F); B = biases.getMat(); }
    if (status.needed()) { status.create(K, 1, CV_32S); S = status.getMat(); }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    parallel_for_(Range(0, K), [&](const Range& r) {
        for (int i = r.start; i < r.end; ++i)
        {
            const PointSetUncertainty u = propagatePoints(triangulator, P.row(i), errors);
            const bool ok = u.status == STATUS_OK;
            for (int a = 0; a < 3; ++a)
            {
                Mn.at<double>(i, a) = ok ? u.mean.at<double>(0, a) : nan;
                if (!B.empty()) B.at<double>(i, a) = ok ? u.bias.at<double>(0, a) : nan;
                for (int b = 0; b < 3; ++b)
                    C.at<double>(i, 3 * a + b) = ok ? u.covariance.at<double>(a, b) : nan;
            }
            if (!S.empty()) S.at<int>(i) = u.status;
        }
    });
}

namespace {

//! propagatePoints() of every propagator of the module: the estimate of the identity, reshaped to points.
PointSetUncertainty propagatePointsWith(const detail::PropagatorCore& core, int method, const Ptr<Triangulator>& tri,
                                        InputArray imagePoints, const InputErrors& errors, InputArray truePoints)
{
    const detail::PointSetProblem prob(tri, imagePoints, errors, truePoints);
    PointSetUncertainty u = prob.emptyResult(method);
    if (u.status != STATUS_OK)
        return u;
    const detail::FunctionEstimate e = core.estimate(prob, detail::IdentityFunction(3 * prob.numPoints()));
    u.status = e.status;
    u.monteCarlo = e.monteCarlo;
    if (e.status != STATUS_OK)
        return u;
    u.mean = e.mean.reshape(1, prob.numPoints()).clone();
    u.bias = u.mean - prob.reference();
    u.covariance = e.covariance;
    return u;
}

//! g and dg/dy at y (3M values); false where g is undefined there.
bool evaluateWithJacobian(const detail::VectorFunction& g, const Mat& y, Mat& value, Mat& J)
{
    value.create(g.dims(), 1, CV_64F);
    J.create(g.dims(), (int)y.total(), CV_64F);
    return g.value(y.ptr<double>(), value.ptr<double>()) && g.jacobian(y.ptr<double>(), J.ptr<double>());
}

// ---- linearization ------------------------------------------------------------------------------------

class LinearizationPropagatorImpl CV_FINAL : public LinearizationPropagator, public detail::PropagatorCore
{
public:
    int method() const CV_OVERRIDE { return METHOD_LINEARIZATION; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.LinearizationPropagator"; }

    PointSetUncertainty propagatePoints(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                        const InputErrors& errors, InputArray truePoints) const CV_OVERRIDE
    {
        return propagatePointsWith(*this, METHOD_LINEARIZATION, triangulator, imagePoints, errors, truePoints);
    }

    detail::FunctionEstimate estimate(const detail::PointSetProblem& prob, const detail::VectorFunction& g) const CV_OVERRIDE
    {
        detail::FunctionEstimate e;
        Mat A, B;
        e.status = prob.linearize(A, B);
        if (e.status != STATUS_OK)
            return e;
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
        if (!evaluateWithJacobian(g, y0, g0, J))
        {
            e.status = STATUS_INVALID_INPUT;
            return e;
        }
        e.mean = g0 + J * shift;
        const Mat cov = J * covY * J.t();
        e.covariance = 0.5 * (cov + cov.t());
        return e;
    }
};

// ---- unscented transform ------------------------------------------------------------------------------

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

class UnscentedPropagatorImpl CV_FINAL : public UnscentedPropagator, public detail::PropagatorCore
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

    PointSetUncertainty propagatePoints(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                        const InputErrors& errors, InputArray truePoints) const CV_OVERRIDE
    {
        return propagatePointsWith(*this, METHOD_UNSCENTED, triangulator, imagePoints, errors, truePoints);
    }

    detail::FunctionEstimate estimate(const detail::PointSetProblem& prob, const detail::VectorFunction& g) const CV_OVERRIDE
    {
        detail::FunctionEstimate e;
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
        parallel_for_(Range(0, L), [&](const Range& r) {
            Mat p, kActive;
            AutoBuffer<double, 48> y(3 * prob.numPoints());
            for (int l = r.start; l < r.end; ++l)
            {
                p = prob.meanP().clone();
                kActive = prob.meanKActive().clone();
                if (l > 0)
                {
                    const int j = (l - 1) % m;
                    const double sign = l <= m ? 1.0 : -1.0;
                    if (j < mp)
                        p += sign * scale * Lp.col(j);
                    else
                        kActive += sign * scale * Lk.col(j - mp);
                }
                st[l] = prob.evaluate(p, kActive, y.data());
                if (st[l] == STATUS_OK && !g.value(y.data(), G.ptr<double>(l)))
                    st[l] = STATUS_INVALID_INPUT;
            }
        });
        for (int l = 0; l < L; ++l)
            if (st[l] != STATUS_OK)
            {
                e.status = st[l];
                return e;
            }
        Mat mean = Mat::zeros(1, q, CV_64F), cov = Mat::zeros(q, q, CV_64F);
        for (int l = 0; l < L; ++l)
            mean += wm[l] * G.row(l);
        for (int l = 0; l < L; ++l)
        {
            const Mat d = G.row(l) - mean;
            cov += wc[l] * (d.t() * d);
        }
        e.mean = mean.t();
        e.covariance = 0.5 * (cov + cov.t());
        return e;
    }

private:
    Params params_;
};

// ---- Monte Carlo --------------------------------------------------------------------------------------

const int kMonteCarloBlock = 1024;

void checkMonteCarloParams(const MonteCarloPropagator::Params& p)
{
    if (p.numSamples < 2)
        CV_Error(Error::StsOutOfRange, format("params.numSamples must be >= 2, got %d", p.numSamples));
    if (!(p.probability > 0 && p.probability < 1))
        CV_Error(Error::StsOutOfRange, format("params.probability must be in (0, 1), got %g", p.probability));
    if (!(p.tolerance >= 0 && std::isfinite(p.tolerance)))
        CV_Error(Error::StsOutOfRange, format("params.tolerance must be >= 0 and finite, got %g", p.tolerance));
    if (p.tolerance > 0 && p.batchSize < 100)
        CV_Error(Error::StsOutOfRange, format("params.batchSize must be >= 100 in the adaptive mode, got %d", p.batchSize));
    if (p.tolerance > 0 && p.maxSamples < 2 * p.batchSize)
        CV_Error(Error::StsOutOfRange, format("params.maxSamples must be >= 2 batchSize in the adaptive mode, got %d",
                                              p.maxSamples));
}

class MonteCarloPropagatorImpl CV_FINAL : public MonteCarloPropagator, public detail::PropagatorCore
{
public:
    explicit MonteCarloPropagatorImpl(const Params& p) : params_(p) {}
    int method() const CV_OVERRIDE { return METHOD_MONTE_CARLO; }
    Params getParams() const CV_OVERRIDE { return params_; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.MonteCarloPropagator"; }

    PointSetUncertainty propagatePoints(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                        const InputErrors& errors, InputArray truePoints) const CV_OVERRIDE
    {
        return propagatePointsWith(*this, METHOD_MONTE_CARLO, triangulator, imagePoints, errors, truePoints);
    }

    detail::FunctionEstimate estimate(const detail::PointSetProblem& prob, const detail::VectorFunction& g) const CV_OVERRIDE
    {
        detail::FunctionEstimate e;
        detail::MonteCarloSampler sampler(prob, (uint64)params_.seed, kMonteCarloBlock);
        Mat Y;                  // all drawn samples of g
        std::vector<uchar> ok;  // per sample
        if (params_.tolerance > 0)
        {
            // GUM S1 7.9: batches until 2 s / sqrt(h) <= delta for every figure of the batch results.
            std::vector<Mat> batchFigures;
            for (int drawn = 0; drawn + params_.batchSize <= params_.maxSamples;)
            {
                Mat Yb;
                std::vector<uchar> okb;
                sampler.draw(drawn, params_.batchSize, g, Yb, okb);
                drawn += params_.batchSize;
                Y.push_back(Yb);
                ok.insert(ok.end(), okb.begin(), okb.end());
                batchFigures.push_back(detail::monteCarloFigures(Yb, okb, params_.probability));
                if (batchFigures.size() >= 2 && detail::batchesConverged(batchFigures, params_.tolerance))
                    break;
            }
        }
        else
            sampler.draw(0, params_.numSamples, g, Y, ok);
        detail::summarizeMonteCarlo(Y, ok, params_.probability, params_.keepSamples, e);
        return e;
    }

private:
    Params params_;
};

}  // namespace

Ptr<LinearizationPropagator> LinearizationPropagator::create() { return makePtr<LinearizationPropagatorImpl>(); }

Ptr<UnscentedPropagator> UnscentedPropagator::create(const UnscentedPropagator::Params& params)
{
    checkUnscentedParams(params);
    return makePtr<UnscentedPropagatorImpl>(params);
}

Ptr<MonteCarloPropagator> MonteCarloPropagator::create(const MonteCarloPropagator::Params& params)
{
    checkMonteCarloParams(params);
    return makePtr<MonteCarloPropagatorImpl>(params);
}

namespace detail {
const PropagatorCore& propagatorCore(const ErrorPropagator& propagator)
{
    const PropagatorCore* core = dynamic_cast<const PropagatorCore*>(&propagator);
    if (!core)
        CV_Error(Error::StsNotImplemented, "propagator must be one of the module's (LinearizationPropagator, "
                                           "UnscentedPropagator, MonteCarloPropagator)");
    return *core;
}
}  // namespace detail

Ptr<ErrorPropagator> createErrorPropagator(int method)
{
    switch (method)
    {
    case METHOD_LINEARIZATION: return LinearizationPropagator::create();
    case METHOD_UNSCENTED: return UnscentedPropagator::create();
    case METHOD_MONTE_CARLO: return MonteCarloPropagator::create();
    default:
        CV_Error(Error::StsOutOfRange,
                 format("method must be METHOD_LINEARIZATION, METHOD_UNSCENTED or METHOD_MONTE_CARLO, got %d", method));
    }
}

void estimateStereoPointUncertainty(InputArray cameraMatrix1, InputArray distCoeffs1, InputArray cameraMatrix2,
                                    InputArray distCoeffs2, InputArray R, InputArray T, InputArray imagePoints1,
                                    InputArray imagePoints2, InputArray imagePointCov, InputArray calibrationCov,
                                    OutputArray points3d, OutputArray pointCovs, OutputArray status, int method)
{
    const Ptr<PinholeRigModel> rig = PinholeRigModel::create(cameraMatrix1, distCoeffs1, cameraMatrix2, distCoeffs2,
                                                             Size(), R, T);
    const Mat stacked = detail::stackStereoImagePoints(imagePoints1, imagePoints2);
    InputErrors errors;
    errors.imagePointCov = imagePointCov.getMat();
    errors.paramCov = calibrationCov.getMat();
    Triangulator::Params tp;
    tp.cost = COST_REPROJECTION;
    const Ptr<Triangulator> tri = Triangulator::create(rig, imagePointCov, tp);
    createErrorPropagator(method)->propagateBatch(tri, stacked, errors, points3d, pointCovs, noArray(), status);
}

}  // namespace stereo_uncertainty
}  // namespace cv
