// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// PointSamplingPropagator (the points' joint Gaussian sampled through the measurement) against Monte Carlo on
// both built-in systems, its determinism, its point non-Gaussianity check, and the UT's negative variance.
#include "test_precomp.hpp"
#include "monte_carlo_statistics.hpp"

#include <boost/math/distributions/normal.hpp>

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;

/** Tolerances: a figure of point sampling (K samples of the points' Gaussian) agrees with Monte Carlo (n
samples of the triangulation) within `claim` plus 4 combined standard errors, sqrt(se_MC^2 + se_PS^2), each
the method's own (of the mean sigma / sqrt(n), of sigma from the fourth moment, of a percentile bound from order
statistics). The claims are the method's approximation errors measured against a 10^6 Monte Carlo on the
reproduction's 64 segments (samples/reproduce/reference, doc/methods/point_sampling.markdown): at most 0.011
sigma for the mean, 1.7% for sigma, 1.3% of the width for a bound with point sampling's own 2*10^4-sample noise
in them (0.5-1.2% for sigma); with 10^6 samples of its own, 0.005 sigma, 0.05%, 0.14% on the segments at 40 mm
tested here. Claims: 0.02 sigma, 1.5%, 2%, beside the 4 combined standard errors. */
const double kSe = 4.0;

using su_test::imagePointsOf;

//! g(y) = y for M points.
class Identity CV_FINAL : public PointFunction
{
public:
    explicit Identity(int n) : n_(n) {}
    int dims() const CV_OVERRIDE { return n_; }
    int value(const double* y, double* g) const CV_OVERRIDE
    {
        std::copy(y, y + n_, g);
        return STATUS_OK;
    }
    int jacobian(const double*, double* J) const CV_OVERRIDE
    {
        std::fill(J, J + n_ * n_, 0.0);
        for (int i = 0; i < n_; ++i)
            J[i * n_ + i] = 1;
        return STATUS_OK;
    }

private:
    int n_;
};

struct Case
{
    std::string name;
    Ptr<ImageFormationModel> model;
    std::vector<Vec3d> X;
    InputErrors errors;
};

InputErrors errorsOf(double sigmaP, const Mat& paramCov = Mat())
{
    InputErrors e;
    e.imagePointCov = Mat(1, 1, CV_64F, Scalar(sigmaP * sigmaP));
    e.paramCov = paramCov;
    return e;
}

//! The example calibration uncertainty of samples/data/paper_endoscope_calib_std.yml, diagonal.
Mat endoscopeCalibrationCov(const ImageFormationModel& endo)
{
    const std::vector<String> names = endo.paramNames();
    Mat cov = Mat::zeros((int)names.size(), (int)names.size(), CV_64F);
    for (int i = 0; i < (int)names.size(); ++i)
    {
        const std::string n = names[i];
        double sd = 0;
        if (n == "fx" || n == "fy") sd = 0.91;
        else if (n == "cx" || n == "cy") sd = 0.5;
        else if (n == "k1") sd = 1e-3;
        else if (n == "n_g") sd = 1e-4;
        else if (n.compare(0, 5, "plane") == 0) sd = n.substr(n.size() - 2) == ".d" ? 1e-3 : 1e-4;
        cov.at<double>(i, i) = sd * sd;
    }
    return cov;
}

MeasurementUncertainty measure(const Ptr<ErrorPropagator>& prop, const Case& c)
{
    const Ptr<Triangulator> tri = Triangulator::create(c.model, c.errors.imagePointCov);
    const Mat X = Mat((int)c.X.size(), 3, CV_64F, (void*)c.X.data()).clone();
    return estimateMeasurementUncertainty(prop, tri, SegmentLength::create(), imagePointsOf(*c.model, c.X), c.errors, X);
}

Ptr<ErrorPropagator> pointSampling(int n, int seed = 20181206)
{
    PointSamplingPropagator::Params p;
    p.numSamples = n;
    p.seed = seed;
    return PointSamplingPropagator::create(p);
}

std::vector<Case> skewedSegments()
{
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope"), rig = builtinModel("paper-rig");
    const std::vector<Vec3d> xEndo = {Vec3d(-0.5, 0, 40), Vec3d(0.5, 0, 40)}, zEndo = {Vec3d(0, 0, 39.5), Vec3d(0, 0, 40.5)};
    const std::vector<Vec3d> xRig = {Vec3d(-5, 0, 3000), Vec3d(5, 0, 3000)};
    return {{"endoscope 1 mm x-segment at 40 mm", endo, xEndo, errorsOf(0.3)},
            {"endoscope 1 mm z-segment at 40 mm, calibration error", endo, zEndo,
             errorsOf(0.3, endoscopeCalibrationCov(*endo))},
            {"rig 10 mm x-segment at 3 m", rig, xRig, errorsOf(1.0)},
            {"rig 10 mm x-segment at 3 m, calibration error", rig, xRig, errorsOf(1.0, su_test::rigCalibrationCov(*rig))}};
}

TEST(StereoUncertainty_PointSampling, skewedSegmentsAgreeWithMonteCarloOnBothSystems)
{
    const int n = 10000;  // both methods; the combined standard errors are then 1.4 times one method's
    MonteCarloPropagator::Params mp;
    mp.numSamples = n;
    const Ptr<ErrorPropagator> mc = MonteCarloPropagator::create(mp), ps = pointSampling(n);
    const Ptr<ErrorPropagator> ut = UnscentedPropagator::create();
    int utOutside = 0;
    for (const Case& c : skewedSegments())
    {
        const MeasurementUncertainty m = measure(mc, c), s = measure(ps, c), u = measure(ut, c);
        ASSERT_EQ(STATUS_OK, m.status) << c.name;
        ASSERT_EQ(STATUS_OK, s.status) << c.name;
        ASSERT_EQ(STATUS_OK, u.status) << c.name;
        EXPECT_EQ(METHOD_POINT_SAMPLING, s.method);
        EXPECT_EQ(n, s.numSamples);
        EXPECT_EQ(0, s.numFailed);
        EXPECT_GT(m.skewness, 0.5) << c.name << ": a skewed case";
        const double W = m.interval.width();
        const double tolMean = 0.02 * m.sigma + kSe * std::hypot(m.stderrMean, s.stderrMean);
        const double tolSigma = 0.015 * m.sigma + kSe * std::hypot(m.stderrSigma, s.stderrSigma);
        const double tolLower = 0.02 * W + kSe * std::hypot(m.stderrLower, s.stderrLower);
        const double tolUpper = 0.02 * W + kSe * std::hypot(m.stderrUpper, s.stderrUpper);
        EXPECT_NEAR(m.mean, s.mean, tolMean) << c.name;
        EXPECT_NEAR(m.sigma, s.sigma, tolSigma) << c.name;
        EXPECT_NEAR(m.interval.lower, s.interval.lower, tolLower) << c.name;
        EXPECT_NEAR(m.interval.upper, s.interval.upper, tolUpper) << c.name;
        EXPECT_NEAR(m.skewness, s.skewness, 0.1 * m.skewness + kSe * std::hypot(m.stderrSkewness, s.stderrSkewness))
            << c.name;
        EXPECT_LE(s.shortestInterval.width(), s.interval.width() + 1e-12) << c.name;
        EXPECT_NEAR(m.trueValue, s.trueValue, 1e-9) << c.name;
        // The tolerances are tight enough to fail the UT (observed sigma +15% .. +51%, lower bound -39% .. -64%).
        if (std::abs(u.sigma - m.sigma) > tolSigma || std::abs(u.mean - u.sigma * 2.0004 - m.interval.lower) > tolLower)
            ++utOutside;
        // The points are near-Gaussian here: the check is small (observed 0.03 .. 0.19).
        EXPECT_GT(s.pointSkewness, 0.0) << c.name;
        EXPECT_LT(s.pointSkewness, 0.3) << c.name;
    }
    EXPECT_EQ(4, utOutside) << "the UT should be outside the tolerances in every case";
}

TEST(StereoUncertainty_PointSampling, reportedStandardErrorsAreTheSamplingScatter)
{
    // 20 seeds of K = 2000 on the endoscope's x-segment: the scatter of the means matches the reported standard
    // error sigma / sqrt(K) (the sample standard deviation of 20 values has a relative error of 1/sqrt(38) = 16%:
    // within 50%, 3 of them).
    const Case c = skewedSegments()[0];
    const int K = 2000, R = 20;
    std::vector<double> means;
    double se = 0;
    for (int r = 0; r < R; ++r)
    {
        const MeasurementUncertainty s = measure(pointSampling(K, 100 + r), c);
        ASSERT_EQ(STATUS_OK, s.status);
        means.push_back(s.mean);
        se += s.stderrMean / R;
    }
    double mu = 0, var = 0;
    for (double m : means)
        mu += m / R;
    for (double m : means)
        var += (m - mu) * (m - mu) / (R - 1);
    EXPECT_NEAR(std::sqrt(var), se, 0.5 * se);
}

TEST(StereoUncertainty_PointSampling, resultsDependOnTheSeedOnlyNotOnTheThreads)
{
    const Case c = skewedSegments()[3];  // with calibration error: the points are correlated
    const int threads = cv::getNumThreads();
    const MeasurementUncertainty a = measure(pointSampling(5000), c);
    cv::setNumThreads(1);
    const MeasurementUncertainty b = measure(pointSampling(5000), c);
    cv::setNumThreads(threads);
    const MeasurementUncertainty d = measure(pointSampling(5000, 7), c);
    ASSERT_EQ(STATUS_OK, a.status);
    EXPECT_EQ(a.mean, b.mean);
    EXPECT_EQ(a.sigma, b.sigma);
    EXPECT_EQ(a.interval.lower, b.interval.lower);
    EXPECT_EQ(a.interval.upper, b.interval.upper);
    EXPECT_NE(a.mean, d.mean);
}

//! A point propagator that returns a given Gaussian of the points (for the sampling basis tests).
class GivenGaussian CV_FINAL : public ErrorPropagator
{
public:
    GivenGaussian(const Mat& mean, const Mat& cov, const Mat& nominal) : mean_(mean), cov_(cov), nominal_(nominal) {}
    int method() const CV_OVERRIDE { return METHOD_UNSCENTED; }
    FunctionUncertainty propagateFunction(const Ptr<Triangulator>&, InputArray, const InputErrors&, const PointFunction&,
                                          const PropagationOptions&) const CV_OVERRIDE
    {
        FunctionUncertainty u;
        u.method = METHOD_UNSCENTED;
        u.mean = mean_.clone();
        u.covariance = cov_.clone();
        u.nominalPoints = nominal_.clone();
        return u;
    }

private:
    Mat mean_, cov_, nominal_;
};

//! |a - b| of every figure of two results, relative to b's sigma.
double largestChange(const MeasurementUncertainty& a, const MeasurementUncertainty& b)
{
    return std::max({std::abs(a.mean - b.mean), std::abs(a.sigma - b.sigma), std::abs(a.interval.lower - b.interval.lower),
                     std::abs(a.interval.upper - b.interval.upper)}) / b.sigma;
}

TEST(StereoUncertainty_PointSampling, aTinyChangeOfThePointsGaussianIsATinyChangeOfTheResult)
{
    // The samples follow the principal axes of the points' covariance S. An eigenvector's sign, and the axes
    // inside a (nearly) repeated eigenvalue, are the eigensolver's arbitrary choice: rounding noise in S decided
    // them, and flipping one axis is another digital shift of its Sobol coordinate, so the result jumped by its
    // sampling error (0.5% of sigma on the rig's 100 mm x-segment at 1 m with calibration error, after a 1e-12
    // change of the triangulation). The basis is now fixed by a convention: a tiny change of S must give a tiny
    // change of every figure.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::vector<Vec3d> X = {Vec3d(-50, 0, 1000), Vec3d(50, 0, 1000)};
    const Mat Xm = Mat(2, 3, CV_64F, (void*)X.data()).clone();
    const Mat mean = Xm.reshape(1, 6).clone();
    const InputErrors e = errorsOf(1.0);
    const Ptr<Triangulator> tri = Triangulator::create(rig, e.imagePointCov);
    const Mat P = imagePointsOf(*rig, X);
    const auto run = [&](const Mat& S) {
        const MeasurementUncertainty u = estimateMeasurementUncertainty(
            PointSamplingPropagator::create(PointSamplingPropagator::Params(), makePtr<GivenGaussian>(mean, S, Xm)), tri,
            SegmentLength::create(), P, e, Xm);
        EXPECT_EQ(STATUS_OK, u.status);
        return u;
    };
    // 1. The Gaussian of that segment (the UT's, rounded): y is uncorrelated with x and z, exactly in theory; the
    // UT leaves rounding noise of either sign (~1e-20) there, which decided the sign of two axes.
    const double s[6][6] = {{0.12379, 0, -0.61586, 0.0084420, 0, -0.12818},
                            {0, 0.041452, 0, 0, 0.012150, 0},
                            {-0.61586, 0, 4.8776, 0.0093759, 0, 1.3756},
                            {0.0084420, 0, 0.0093759, 0.047935, 0, -0.15726},
                            {0, 0.012150, 0, 0, 0.041245, 0},
                            {-0.12818, 0, 1.3756, -0.15726, 0, 4.2945}};
    const Mat S0 = Mat(6, 6, CV_64F, (void*)s).clone();
    const MeasurementUncertainty r0 = run(S0);
    for (const double noise : {2.5e-21, -4e-21, 1e-20, -1e-20})
    {
        Mat S = S0.clone();
        for (const int i : {1, 4})
            for (const int j : {0, 2, 3, 5})
                S.at<double>(i, j) = S.at<double>(j, i) = noise * (1 + 0.1 * i - 0.07 * j);
        EXPECT_LE(largestChange(run(S), r0), 1e-9) << "noise " << noise;
    }
    // 2. Two points with the same covariance, uncorrelated (a rig symmetric about the segment's centre, no
    // calibration error): every eigenvalue is repeated, and a coupling of +-1e-15 turns the axes by 45 degrees.
    Mat T0 = Mat::zeros(6, 6, CV_64F);
    for (const int b : {0, 3})
    {
        T0.at<double>(b, b) = 0.26;
        T0.at<double>(b + 1, b + 1) = 0.25;
        T0.at<double>(b + 2, b + 2) = 234;
        T0.at<double>(b, b + 2) = T0.at<double>(b + 2, b) = 3.2;
    }
    const MeasurementUncertainty t0 = run(T0);
    for (const double c : {1e-15, -1e-15, 3e-14})
    {
        Mat T = T0.clone();
        for (const int i : {0, 1, 2})
            T.at<double>(i, i + 3) = T.at<double>(i + 3, i) = c * (i + 1);
        EXPECT_LE(largestChange(run(T), t0), 1e-9) << "coupling " << c;
    }
}

TEST(StereoUncertainty_PointSampling, aTinyChangeOfTheImagePointsIsATinyChangeOfTheResult)
{
    // The same through the UT: the rig's 100 mm x-segment at 1 m with calibration error, the image points moved
    // by 1e-9 px (the points move by ~1e-12 of their depth, as an extra solver step would move them).
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::vector<Vec3d> X = {Vec3d(-50, 0, 1000), Vec3d(50, 0, 1000)};
    const InputErrors e = errorsOf(1.0, su_test::rigCalibrationCov(*rig));
    const Ptr<Triangulator> tri = Triangulator::create(rig, e.imagePointCov);
    const Mat Xm = Mat(2, 3, CV_64F, (void*)X.data()).clone();
    const Mat P0 = imagePointsOf(*rig, X);
    const Ptr<ErrorPropagator> ps = pointSampling(4096);
    const MeasurementUncertainty r0 = estimateMeasurementUncertainty(ps, tri, SegmentLength::create(), P0, e, Xm);
    ASSERT_EQ(STATUS_OK, r0.status);
    for (int k = 0; k < 8; ++k)
    {
        Mat P = P0.clone();
        for (int i = 0; i < (int)P.total(); ++i)
            P.at<double>(i) += 1e-9 * std::sin(1.0 + 7 * k + 3 * i);
        const MeasurementUncertainty r = estimateMeasurementUncertainty(ps, tri, SegmentLength::create(), P, e, Xm);
        ASSERT_EQ(STATUS_OK, r.status);
        EXPECT_LE(largestChange(r, r0), 1e-6) << "perturbation " << k;
    }
}

TEST(StereoUncertainty_PointSampling, pointSkewnessCheckPredictsTheMonteCarloSkewnessOfThePoint)
{
    // One endoscope point at 40 mm, sigma_p = 1 px: the depth's skewness along the major axis, from 2*10^4 Monte
    // Carlo samples (s.e. sqrt(6 / n) = 0.017), against 6 b / sigma of the UT's bias (observed 0.31 and 0.31).
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = errorsOf(1.0);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    const Mat P = imagePointsOf(*endo, {Vec3d(0, 0, 40)});
    MonteCarloPropagator::Params mp;
    mp.numSamples = 20000;
    mp.keepSamples = true;
    const PointSetUncertainty mc = MonteCarloPropagator::create(mp)->propagatePoints(tri, P, e);
    ASSERT_EQ(STATUS_OK, mc.status);
    Mat ev, evec;
    cv::eigen(mc.covariance, ev, evec);
    const Mat v = evec.row(0).t(), t = mc.monteCarlo.samples * v;
    double mu = cv::mean(t)[0], m2 = 0, m3 = 0;
    for (int i = 0; i < t.rows; ++i)
    {
        const double d = t.at<double>(i) - mu;
        m2 += d * d / t.rows;
        m3 += d * d * d / t.rows;
    }
    const double skew = std::abs(m3 / std::pow(m2, 1.5));
    const FunctionUncertainty s = pointSampling(1000)->propagateFunction(tri, P, e, Identity(3));
    ASSERT_EQ(STATUS_OK, s.status);
    EXPECT_NEAR(skew, s.pointSkewness, 0.05 * skew + kSe * std::sqrt(6.0 / t.rows));
    EXPECT_GT(s.pointSkewness, 0.25);
}

TEST(StereoUncertainty_PointSampling, gaussianPointsCheckFlagsTheResultAboveItsLimitAndStillReturnsIt)
{
    // The endoscope's 1 mm x-segment at 40 mm, Monte Carlo and point sampling with n = 10^5 each (the combined
    // standard error of the mean difference is 0.0045 sigma). samples/reproduce/reference/point_check_1e6.csv
    // (10^6 each) has the mean error 0.026 sigma at sigma_p = 1 px (check 0.31) and 0.095 sigma at 2 px (check
    // 0.61); the goal is 0.05 sigma, the default limit 0.4. Below the limit: no flag and the goal holds to within
    // the standard error; above: the flag, the result still returned, and the goal visibly missed.
    const int n = 100000;
    MonteCarloPropagator::Params mp;
    mp.numSamples = n;
    const Ptr<ErrorPropagator> mc = MonteCarloPropagator::create(mp), ps = pointSampling(n);
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const std::vector<Vec3d> X = {Vec3d(-0.5, 0, 40), Vec3d(0.5, 0, 40)};
    for (double sigmaP : {1.0, 2.0})
    {
        const Case c = {"sigma_p " + std::to_string(sigmaP), endo, X, errorsOf(sigmaP)};
        const MeasurementUncertainty m = measure(mc, c), s = measure(ps, c);
        ASSERT_EQ(STATUS_OK, m.status) << c.name;
        ASSERT_EQ(STATUS_OK, s.status) << c.name;
        const double se = std::hypot(m.stderrMean, s.stderrMean), err = std::abs(s.mean - m.mean);
        const bool above = sigmaP > 1.5;
        EXPECT_EQ(above, s.pointSkewness > 0.4) << c.name << ": " << s.pointSkewness;
        EXPECT_EQ(above, s.nonGaussianPoints) << c.name;
        EXPECT_TRUE(std::isfinite(s.mean) && s.sigma > 0 && s.interval.width() > 0) << c.name;
        if (above)
            EXPECT_GT(err, 0.05 * m.sigma + kSe * se) << c.name << ": the flag marks a missed goal";
        else
            EXPECT_LT(err, 0.05 * m.sigma + kSe * se) << c.name;
        EXPECT_FALSE(m.nonGaussianPoints) << "Monte Carlo has no such check";
    }
    // The limit is the user's: raised above the check, no flag; the same numbers.
    PointSamplingPropagator::Params p;
    p.numSamples = 2000;
    const Case c = {"sigma_p 2", endo, X, errorsOf(2.0)};
    const MeasurementUncertainty a = measure(PointSamplingPropagator::create(p), c);
    p.maxPointSkewness = 1.0;
    const MeasurementUncertainty b = measure(PointSamplingPropagator::create(p), c);
    EXPECT_TRUE(a.nonGaussianPoints);
    EXPECT_FALSE(b.nonGaussianPoints);
    EXPECT_EQ(a.mean, b.mean);
    EXPECT_EQ(a.interval.upper, b.interval.upper);
}

TEST(StereoUncertainty_PointSampling, pointsAreTheUnscentedTransformsToSamplingError)
{
    const Case c = skewedSegments()[2];
    const Ptr<Triangulator> tri = Triangulator::create(c.model, c.errors.imagePointCov);
    const Mat P = imagePointsOf(*c.model, c.X);
    const PointSetUncertainty ut = UnscentedPropagator::create()->propagatePoints(tri, P, c.errors);
    const PointSetUncertainty ps = pointSampling(20000)->propagatePoints(tri, P, c.errors);
    ASSERT_EQ(STATUS_OK, ps.status);
    EXPECT_EQ(METHOD_POINT_SAMPLING, ps.method);
    for (int i = 0; i < 6; ++i)
    {
        const double sd = std::sqrt(ut.covariance.at<double>(i, i));
        EXPECT_NEAR(ut.mean.at<double>(i / 3, i % 3), ps.mean.at<double>(i / 3, i % 3), kSe * sd / std::sqrt(20000.0));
        EXPECT_NEAR(sd, std::sqrt(ps.covariance.at<double>(i, i)), kSe * sd / std::sqrt(2 * 20000.0));
    }
}

TEST(StereoUncertainty_PointSampling, negativeUnscentedVarianceIsAStatusNotAClamp)
{
    // kappa = -7 with m = 8 random image coordinates: m + lambda = 1, centre weight -7. On the endoscope's skewed
    // x-segment the weighted variance of r comes out negative: STATUS_NEGATIVE_VARIANCE, not sigma = 0.
    const Case c = skewedSegments()[0];
    UnscentedPropagator::Params up;
    up.kappa = -7;
    const Ptr<ErrorPropagator> ut = UnscentedPropagator::create(up);
    const MeasurementUncertainty u = measure(ut, c);
    EXPECT_EQ(STATUS_NEGATIVE_VARIANCE, u.status);
    EXPECT_EQ("negative_variance", measurementStatusName(u.status));
    // The paper's kappa = 4 on the same segment is fine.
    EXPECT_EQ(STATUS_OK, measure(UnscentedPropagator::create(), c).status);
}

TEST(StereoUncertainty_PointSampling, normalQuantileIsBoostsToRounding)
{
    // AS 241 (the sampler's Phi^-1) against boost::math::quantile over its three branches: |p - 0.5| <= 0.425,
    // the tails down to exp(-25), and beyond, to the smallest u the sampler makes (2^-54).
    const boost::math::normal_distribution<double> normal;
    std::vector<double> ps = {0x1p-54, 1e-15, 1e-12, 1.3e-11, 1.5e-11, 1e-6, 0.02, 0.074, 0.076, 0.3, 0.5, 0.7, 0.924,
                              0.926, 0.99, 1 - 1e-9, 1 - 0x1p-53};
    for (int i = 1; i < 1000; ++i)
        ps.push_back(i / 1000.0);
    for (double p : ps)
    {
        const double z = boost::math::quantile(normal, p), y = cv::stereo_uncertainty::detail::standardNormalQuantile(p);
        EXPECT_NEAR(z, y, 1e-14 * std::max(1.0, std::abs(z))) << "p = " << p;
    }
    EXPECT_EQ(0.0, cv::stereo_uncertainty::detail::standardNormalQuantile(0.5));
}

TEST(StereoUncertainty_PointSampling, badParametersNameTheField)
{
    PointSamplingPropagator::Params p;
    p.numSamples = 1;
    EXPECT_THROW(PointSamplingPropagator::create(p), cv::Exception);
    try
    {
        PointSamplingPropagator::create(p);
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string::npos, e.err.find("numSamples")) << e.err;
    }
    p = PointSamplingPropagator::Params();
    p.probability = 1;
    EXPECT_THROW(PointSamplingPropagator::create(p), cv::Exception);
    for (double bad : {-0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    {
        p = PointSamplingPropagator::Params();
        p.maxPointSkewness = bad;
        try
        {
            PointSamplingPropagator::create(p);
            ADD_FAILURE() << "maxPointSkewness " << bad << " accepted";
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(std::string::npos, e.err.find("maxPointSkewness")) << e.err;
        }
    }
    const Ptr<PointSamplingPropagator> ps = PointSamplingPropagator::create();
    EXPECT_EQ(METHOD_UNSCENTED, ps->getPointPropagator()->method());
    EXPECT_EQ(4096, ps->getParams().numSamples);
    EXPECT_EQ(METHOD_POINT_SAMPLING, createErrorPropagator(METHOD_POINT_SAMPLING)->method());
}

}  // namespace
}  // namespace opencv_test
