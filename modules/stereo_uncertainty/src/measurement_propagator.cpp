// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The error of a measurement r of M points: r's moments through a propagator (eq. (11), eq. (14), Monte Carlo),
// the paper's interval analysis over the points' confidence region, and the exact range over the ellipsoid.
// Every method runs on the stacked problem of the M points through the propagator's public interface,
// ErrorPropagator::propagateFunction(), with r as the function g of the stacked points: any propagator works,
// the module's own and the user's.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "measurement_range.hpp"
#include "monte_carlo_statistics.hpp"

#include <Eigen/Eigenvalues>

namespace cv {
namespace stereo_uncertainty {

namespace {

/** g(y) = r(y) (q = 1), or g(y) = (y, r(y)) (q = 3M + 1) when the points' own moments are needed too: one
propagation then gives both. Where r or its gradient is not defined, the status is MEASUREMENT_DEGENERATE. */
class MeasurementFunction CV_FINAL : public PointFunction
{
public:
    MeasurementFunction(const Measurement& m, int M, bool withPoints) : m_(m), M_(M), withPoints_(withPoints) {}
    int dims() const CV_OVERRIDE { return withPoints_ ? 3 * M_ + 1 : 1; }
    int value(const double* y, double* out) const CV_OVERRIDE
    {
        double r;
        if (m_.value(y, M_, r) != MEASUREMENT_OK || !std::isfinite(r))
            return MEASUREMENT_DEGENERATE;
        if (withPoints_)
            std::copy(y, y + 3 * M_, out);
        out[dims() - 1] = r;
        return STATUS_OK;
    }
    int jacobian(const double* y, double* J) const CV_OVERRIDE
    {
        const int n = 3 * M_, q = dims();
        std::fill(J, J + q * n, 0.0);
        if (withPoints_)
            for (int i = 0; i < n; ++i)
                J[i * n + i] = 1.0;
        return m_.gradient(y, M_, J + (q - 1) * n) == MEASUREMENT_OK ? (int)STATUS_OK : (int)MEASUREMENT_DEGENERATE;
    }

private:
    const Measurement& m_;
    int M_;
    bool withPoints_;
};

//! Whether the estimate comes from samples (Monte Carlo, or any propagator that reports samples).
bool fromSamples(const FunctionUncertainty& e) { return e.monteCarlo.numSamples > 0; }

void checkParams(const MeasurementPropagator::Params& p)
{
    if (!(p.probability > 0 && p.probability < 1))
        CV_Error(Error::StsOutOfRange, format("params.probability must be in (0, 1), got %g", p.probability));
    if (p.analysis != ANALYSIS_MOMENTS && p.analysis != ANALYSIS_INTERVAL && p.analysis != ANALYSIS_ELLIPSOID)
        CV_Error(Error::StsOutOfRange,
                 format("params.analysis must be ANALYSIS_MOMENTS, ANALYSIS_INTERVAL or ANALYSIS_ELLIPSOID, got %d", p.analysis));
    if (p.region != REGION_CIRCUMSCRIBED_BOX && p.region != REGION_PROBABILITY_BOX && p.region != REGION_MARGINAL_BOX)
        CV_Error(Error::StsOutOfRange, format("params.region must be REGION_CIRCUMSCRIBED_BOX, REGION_PROBABILITY_BOX or "
                                              "REGION_MARGINAL_BOX, got %d", p.region));
    if (p.decorrelation != DECORRELATION_SYMMETRIC && p.decorrelation != DECORRELATION_PRINCIPAL_AXES)
        CV_Error(Error::StsOutOfRange, format("params.decorrelation must be DECORRELATION_SYMMETRIC or "
                                              "DECORRELATION_PRINCIPAL_AXES, got %d", p.decorrelation));
    if (p.degreesOfFreedom < 0)
        CV_Error(Error::StsOutOfRange, format("params.degreesOfFreedom must be >= 0 (0: the rank), got %d", p.degreesOfFreedom));
    if (p.histogramBins < 1)
        CV_Error(Error::StsOutOfRange, format("params.histogramBins must be >= 1, got %d", p.histogramBins));
}

/** Whether every number the result reports is finite (the region analyses: also the points' moments). An
estimate with status OK and a NaN or infinite figure is a numerical failure, MEASUREMENT_NOT_FINITE: no method
may report a non-finite number as valid (cv::FileStorage, for one, writes NaN as ".Nan", which is not JSON). */
bool resultIsFinite(const MeasurementUncertainty& u, bool sampled)
{
    const double v[] = {u.mean, u.bias, u.sigma, u.interval.lower, u.interval.upper};
    for (double x : v)
        if (!std::isfinite(x))
            return false;
    if (u.analysis != ANALYSIS_MOMENTS)
        return std::isfinite(u.regionQuantile) && cv::checkRange(u.points.mean) && cv::checkRange(u.points.covariance);
    if (!sampled)
        return true;
    const double w[] = {u.stderrMean, u.stderrSigma, u.stderrLower, u.stderrUpper, u.shortestInterval.lower,
                        u.shortestInterval.upper, u.stderrShortestLower, u.stderrShortestUpper, u.skewness,
                        u.stderrSkewness};
    for (double x : w)
        if (!std::isfinite(x))
            return false;
    return cv::checkRange(u.histogramEdges) && cv::checkRange(u.samples);
}

String pointCountText(const Measurement& m)
{
    return m.acceptsNumPoints(m.numPoints() + 1) ? format("%d or more", m.numPoints()) : format("%d", m.numPoints());
}

class MeasurementPropagatorImpl CV_FINAL : public MeasurementPropagator
{
public:
    MeasurementPropagatorImpl(const Ptr<ErrorPropagator>& propagator, const Params& params)
        : propagator_(propagator), params_(params)
    {}

    Params getParams() const CV_OVERRIDE { return params_; }
    Ptr<ErrorPropagator> getPropagator() const CV_OVERRIDE { return propagator_; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.MeasurementPropagator"; }

    MeasurementUncertainty estimate(const Ptr<Triangulator>& tri, const Ptr<Measurement>& meas, InputArray imagePoints,
                                    const InputErrors& errors, InputArray truePoints) const CV_OVERRIDE
    {
        if (!tri)
            CV_Error(Error::StsNullPtr, "triangulator must not be null");
        if (!meas)
            CV_Error(Error::StsNullPtr, "measurement must not be null");
        const int N = tri->getModel()->numViews();
        const Mat P = detail::toPointMatrix(imagePoints, 2 * N, "imagePoints");
        const int M = P.rows;
        if (!meas->acceptsNumPoints(M))
            CV_Error(Error::StsBadSize, format("imagePoints: the %s measurement takes %s points (one per row), got %d",
                                               meas->kind().c_str(), pointCountText(*meas).c_str(), M));
        Mat X;
        if (!truePoints.empty())
        {
            X = detail::toPointMatrix(truePoints, 3, "truePoints");
            if (X.rows != M)
                CV_Error(Error::StsBadSize, format("truePoints must have one row per row of imagePoints (%d), got %d", M, X.rows));
            detail::checkFinite(X, "truePoints");
            const String why = meas->degeneracy(X.ptr<double>(), M);
            if (!why.empty())
                CV_Error(Error::StsBadArg, "truePoints: " + why);
        }
        // One propagation of g = r (moments) or g = (y, r) (the region analyses), with this object's P for the
        // intervals of a sampling method and its samples when the analysis needs them (the shortest interval,
        // the histogram). The propagator's own parameters are used as they are.
        const bool momentsOnly = params_.analysis == ANALYSIS_MOMENTS;
        const MeasurementFunction g(*meas, M, !momentsOnly);
        PropagationOptions options;
        options.probability = params_.probability;
        options.keepSamples = momentsOnly;
        const FunctionUncertainty e = propagator_->propagateFunction(tri, P, errors, g, options);
        MeasurementUncertainty u;
        u.method = propagator_->method();
        u.analysis = params_.analysis;
        u.status = e.status;
        if (e.nominalPoints.empty())
        {
            if (e.status == STATUS_OK)
                CV_Error(Error::StsError, "propagator: its propagateFunction() reported STATUS_OK without the "
                                          "nominalPoints (FunctionUncertainty::nominalPoints)");
            return u;  // the nominal triangulation failed: only the status is valid
        }
        const Mat ref = X.empty() ? e.nominalPoints : X;
        if (X.empty())
        {
            const String why = meas->degeneracy(ref.ptr<double>(), M);
            if (!why.empty())
                CV_Error(Error::StsBadArg, "truePoints (the triangulated imagePoints): " + why);
        }
        meas->value(ref.ptr<double>(), M, u.trueValue);
        u.numSamples = e.monteCarlo.numSamples;
        u.numFailed = e.monteCarlo.numFailed;
        u.pointSkewness = e.pointSkewness;
        u.nonGaussianPoints = e.nonGaussianPoints;
        if (u.status == STATUS_OK)
        {
            if (momentsOnly)
                moments(e, u);
            else
                region(e, ref, *meas, u);
        }
        if (u.status == STATUS_OK && !resultIsFinite(u, fromSamples(e)))
            u.status = MEASUREMENT_NOT_FINITE;
        return u;
    }

private:
    void setMoments(const FunctionUncertainty& e, int index, MeasurementUncertainty& u) const
    {
        u.mean = e.mean.at<double>(index);
        const double var = e.covariance.at<double>(index, index);
        if (var < 0)  // a propagator's estimate that is not a variance (the UT's own case is its status)
            u.status = STATUS_NEGATIVE_VARIANCE;
        u.sigma = std::sqrt(std::max(0.0, var));
        u.bias = u.mean - u.trueValue;
    }

    void moments(const FunctionUncertainty& e, MeasurementUncertainty& u) const
    {
        const double P = params_.probability;
        setMoments(e, 0, u);
        if (u.status != STATUS_OK)
            return;
        if (!fromSamples(e))
        {
            const double z = normalQuantile(0.5 * (1 + P));
            u.interval = Interval(u.mean - z * u.sigma, u.mean + z * u.sigma, P);
            return;
        }
        const MonteCarloStatistics& mc = e.monteCarlo;
        u.interval = Interval(mc.lower.at<double>(0), mc.upper.at<double>(0), P);
        u.stderrMean = mc.stderrMean.at<double>(0);
        u.stderrSigma = mc.stderrSigma.at<double>(0);
        u.stderrLower = mc.stderrLower.at<double>(0);
        u.stderrUpper = mc.stderrUpper.at<double>(0);
        CV_Assert(mc.samples.type() == CV_64F && mc.samples.isContinuous());
        std::vector<double> v(mc.samples.ptr<double>(), mc.samples.ptr<double>() + mc.samples.total());
        detail::sampleSkewness(v, u.skewness, u.stderrSkewness);  // in sample order, before v is reordered
        detail::shortestCoverageInterval(v, P, u.shortestInterval, u.stderrShortestLower, u.stderrShortestUpper);
        detail::histogram(v, params_.histogramBins, u.histogramCounts, u.histogramEdges);
        if (params_.keepSamples)
            u.samples = mc.samples;
    }

    void region(const FunctionUncertainty& e, const Mat& reference, const Measurement& meas,
                MeasurementUncertainty& u) const
    {
        const double P = params_.probability;
        const int M = reference.rows, n = 3 * M;
        setMoments(e, n, u);
        if (u.status != STATUS_OK)
            return;
        const Mat mean = e.mean.rowRange(0, n).clone(), cov = e.covariance(Rect(0, 0, n, n)).clone();
        u.points.method = u.method;
        u.points.status = STATUS_OK;
        u.points.mean = mean.reshape(1, M).clone();
        u.points.bias = u.points.mean - reference;
        u.points.covariance = cov;
        if (!cv::checkRange(mean) || !cv::checkRange(cov))
        {
            u.status = MEASUREMENT_NOT_FINITE;
            return;
        }

        // Decorrelation (Jiang et al. 2016): Sigma_y = V diag(lambda) V^T, z = V^T (y - m) uncorrelated.
        // Both regions are built from Sigma_y's positive part: eigenvalues at or below 1e-12 lambda_max are
        // dropped. These are the directions without randomness (zero variance up to rounding) and, for a UT with
        // negative centre weights (lambda < 0 in UnscentedPropagator), the negative eigenvalues of an estimate
        // that is then indefinite: a confidence ellipsoid (y - m)^T Sigma^-1 (y - m) <= c exists only for a PSD
        // Sigma, and Sigma_+ = V diag(max(lambda, 0)) V^T is the PSD matrix nearest to Sigma_y (in the Frobenius
        // norm; Higham 1988). The region lies in the span of the kept eigenvectors; by default d counts them.
        Eigen::MatrixXd S(n, n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                S(i, j) = 0.5 * (cov.at<double>(i, j) + cov.at<double>(j, i));
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
        const Eigen::VectorXd lambda = es.eigenvalues();
        const double lmax = std::max(0.0, lambda.maxCoeff());
        std::vector<int> kept;  // the random directions: lambda_j above rounding
        for (int j = 0; j < n; ++j)
            if (lambda(j) > 1e-12 * lmax && lambda(j) > 0)
                kept.push_back(j);
        const int rank = (int)kept.size();
        const int d = params_.degreesOfFreedom > 0 ? params_.degreesOfFreedom : std::max(1, rank);
        u.regionDof = d;
        const Eigen::Map<const Eigen::VectorXd> m(mean.ptr<double>(), n);

        Eigen::MatrixXd W(n, rank);  // y = m + W w with w uncorrelated, of unit variances
        for (int a = 0; a < rank; ++a)
            W.col(a) = es.eigenvectors().col(kept[a]) * std::sqrt(lambda(kept[a]));

        if (params_.analysis == ANALYSIS_ELLIPSOID)
        {
            const double c = chiSquaredQuantile(P, d);  // the ellipsoid: |w|^2 <= c
            u.regionQuantile = c;
            double lo = 0, hi = 0;
            u.status = detail::measurementRangeOverBall(meas, M, m, W, std::sqrt(c), lo, hi);
            if (u.status == MEASUREMENT_OK)
                u.interval = Interval(lo, hi, P);
            return;
        }

        double c = 0;  // the box: |z_j| <= sqrt(c) for decorrelated z of unit variances
        if (params_.region == REGION_CIRCUMSCRIBED_BOX)
            c = chiSquaredQuantile(P, d);
        else if (params_.region == REGION_PROBABILITY_BOX)
            c = std::pow(normalQuantile(0.5 * (1 + std::pow(P, 1.0 / d))), 2);
        else
            c = std::pow(normalQuantile(0.5 * (1 + P)), 2);
        u.regionQuantile = c;
        // y = m + T z: T = W (principal axes) or T = W V_r^T = Sigma_y^(1/2) (the symmetric square root).
        Eigen::MatrixXd T = W;
        if (params_.decorrelation == DECORRELATION_SYMMETRIC)
        {
            Eigen::MatrixXd Vr(n, rank);
            for (int a = 0; a < rank; ++a)
                Vr.col(a) = es.eigenvectors().col(kept[a]);
            T = W * Vr.transpose();
        }
        std::vector<ia::AffineForm> coords(n);
        for (int i = 0; i < n; ++i)
        {
            coords[i].center = m(i);
            coords[i].coeffs.resize(T.cols());
            for (int a = 0; a < (int)T.cols(); ++a)
                coords[i].coeffs[a] = T(i, a) * std::sqrt(c);
        }
        ia::Interval r;
        const int st = meas.intervalValue(coords.data(), M, r);
        u.status = st;
        if (st == MEASUREMENT_OK || st == MEASUREMENT_UNBOUNDED)
            u.interval = Interval(r.lower, r.upper, P);
    }

    Ptr<ErrorPropagator> propagator_;
    Params params_;
};

}  // namespace

Ptr<MeasurementPropagator> MeasurementPropagator::create(const Ptr<ErrorPropagator>& propagator, const Params& params)
{
    if (!propagator)
        CV_Error(Error::StsNullPtr, "propagator must not be null");
    checkParams(params);
    return makePtr<MeasurementPropagatorImpl>(propagator, params);
}

MeasurementUncertainty estimateMeasurementUncertainty(const Ptr<ErrorPropagator>& propagator,
                                                      const Ptr<Triangulator>& triangulator,
                                                      const Ptr<Measurement>& measurement, InputArray imagePoints,
                                                      const InputErrors& errors, InputArray truePoints,
                                                      double probability, int analysis)
{
    MeasurementPropagator::Params p;
    p.probability = probability;
    p.analysis = analysis;
    return MeasurementPropagator::create(propagator, p)->estimate(triangulator, measurement, imagePoints, errors,
                                                                  truePoints);
}

}  // namespace stereo_uncertainty
}  // namespace cv
