// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "test_precomp.hpp"

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;

// ---- helpers ------------------------------------------------------------------------------------------

//! Stacked image points (one row per world point) of points every view sees.
using su_test::imagePointsOf;

Mat pointMatrix(const std::vector<Vec3d>& X) { return Mat((int)X.size(), 3, CV_64F, (void*)X.data()).clone(); }

std::vector<double> flat(const std::vector<Vec3d>& X)
{
    std::vector<double> v;
    for (const Vec3d& x : X)
        v.insert(v.end(), {x[0], x[1], x[2]});
    return v;
}

InputErrors isotropic(double sigmaP)
{
    InputErrors e;
    e.imagePointCov = Mat(1, 1, CV_64F, Scalar(sigmaP * sigmaP));
    return e;
}

MeasurementUncertainty estimateWith(const Ptr<ErrorPropagator>& prop, int analysis, const Ptr<Triangulator>& tri,
                                    const Ptr<Measurement>& m, const std::vector<Vec3d>& X, const InputErrors& e,
                                    double P = 0.9545)
{
    MeasurementPropagator::Params p;
    p.analysis = analysis;
    p.probability = P;
    return MeasurementPropagator::create(prop, p)->estimate(tri, m, imagePointsOf(*tri->getModel(), X), e, pointMatrix(X));
}

Ptr<ErrorPropagator> monteCarlo(int n, int seed = 20181206)
{
    MonteCarloPropagator::Params mp;
    mp.numSamples = n;
    mp.seed = seed;
    return MonteCarloPropagator::create(mp);
}

std::vector<Vec3d> xSegment(double z, double r) { return {Vec3d(-r / 2, 0, z), Vec3d(r / 2, 0, z)}; }
std::vector<Vec3d> zSegment(double z, double r) { return {Vec3d(0, 0, z - r / 2), Vec3d(0, 0, z + r / 2)}; }

//! "e.err names `what`".
template <class F>
void expectThrowMentioning(F f, const std::string& what)
{
    try
    {
        f();
        ADD_FAILURE() << "no exception; expected one mentioning '" << what << "'";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string::npos, e.err.find(what)) << e.err;
    }
}

/** Monte Carlo tolerances (n samples, fixed seed): a method's figure agrees with Monte Carlo within `claim`
(the accuracy the method is claimed to have) plus 4 Monte Carlo standard errors (a correct method then fails
with probability ~6e-5 per comparison). The standard errors are the MC's own: of the mean sigma / sqrt(n), of
sigma from the sample fourth moment, of a percentile bound from order statistics. */
const double kSe = 4.0;

// ---- values and gradients -----------------------------------------------------------------------------

TEST(StereoUncertainty_Measurement, valuesMatchClosedForms)
{
    double r;
    // A 3-4-5 triangle in the plane z = 2: sides 3, 4, 5, area 6, right angle at the first point.
    const std::vector<Vec3d> T = {Vec3d(0, 0, 2), Vec3d(3, 0, 2), Vec3d(0, 4, 2)};
    ASSERT_EQ(MEASUREMENT_OK, SegmentLength::create()->evaluate(std::vector<Vec3d>{T[1], T[2]}, r));
    EXPECT_NEAR(5.0, r, 1e-15);
    ASSERT_EQ(MEASUREMENT_OK, TriangleArea::create()->evaluate(T, r));
    EXPECT_NEAR(6.0, r, 1e-14);
    ASSERT_EQ(MEASUREMENT_OK, AngleBetweenSegments::create(3)->evaluate(std::vector<Vec3d>{T[1], T[0], T[2]}, r));
    EXPECT_NEAR(CV_PI / 2, r, 1e-15);
    // Two segments at 60 degrees, given by 4 points.
    ASSERT_EQ(MEASUREMENT_OK, AngleBetweenSegments::create(4)->evaluate(
                                  std::vector<Vec3d>{Vec3d(1, 1, 1), Vec3d(3, 1, 1), Vec3d(5, 5, 5), Vec3d(6, 5 + std::sqrt(3.0), 5)}, r));
    EXPECT_NEAR(CV_PI / 3, r, 1e-15);
    // Distance of (0, 4, 2) from the line through (0, 0, 2) and (3, 0, 2): 4; of (1, 1, 7) from the plane z = 2: 5.
    ASSERT_EQ(MEASUREMENT_OK, PointLineDistance::create()->evaluate(std::vector<Vec3d>{T[2], T[0], T[1]}, r));
    EXPECT_NEAR(4.0, r, 1e-14);
    ASSERT_EQ(MEASUREMENT_OK, PointPlaneDistance::create()->evaluate(std::vector<Vec3d>{Vec3d(1, 1, 7), T[0], T[1], T[2]}, r));
    EXPECT_NEAR(5.0, r, 1e-14);
    ASSERT_EQ(MEASUREMENT_OK, PolylineLength::create()->evaluate(std::vector<Vec3d>{T[0], T[1], T[2], T[0]}, r));
    EXPECT_NEAR(12.0, r, 1e-14);
    EXPECT_EQ("mm^2", TriangleArea::create()->unit());
    EXPECT_EQ("rad", createMeasurement("angle", 4)->unit());
    EXPECT_EQ(4, createMeasurement("angle", 4)->numPoints());
    EXPECT_EQ("point-plane", createMeasurement("point-plane")->kind());
}

//! A user's own measurement with no gradient of its own: the height of point 2 above point 1 (linear).
class Height CV_FINAL : public Measurement
{
public:
    int numPoints() const CV_OVERRIDE { return 2; }
    String kind() const CV_OVERRIDE { return "height"; }
    int value(const double* x, int, double& r) const CV_OVERRIDE
    {
        r = x[5] - x[2];
        return MEASUREMENT_OK;
    }
};

//! A user's segment length with an analytic gradient: the same r as SegmentLength, but through the generic
//! (multi-start projected Newton) ellipsoid range instead of the exact secular equation.
class UserLength CV_FINAL : public Measurement
{
public:
    int numPoints() const CV_OVERRIDE { return 2; }
    String kind() const CV_OVERRIDE { return "user-length"; }
    int value(const double* x, int, double& r) const CV_OVERRIDE
    {
        r = std::sqrt(sq(x[3] - x[0]) + sq(x[4] - x[1]) + sq(x[5] - x[2]));
        return MEASUREMENT_OK;
    }
    int gradient(const double* x, int, double* g) const CV_OVERRIDE
    {
        double r;
        value(x, 2, r);
        if (r == 0)
            return MEASUREMENT_DEGENERATE;
        for (int a = 0; a < 3; ++a)
        {
            g[3 + a] = (x[3 + a] - x[a]) / r;
            g[a] = -g[3 + a];
        }
        return MEASUREMENT_OK;
    }

private:
    static double sq(double v) { return v * v; }
};

TEST(StereoUncertainty_Measurement, gradientsMatchCentralDifferences)
{
    // Generic configurations: random points in a 20 mm cube (no degeneracy). Central differences with step
    // 1e-6 mm have a truncation error ~1e-12 |r'''| and a rounding error ~1e-16 |r| / 1e-6 = 1e-10 |r|; the
    // derivatives are O(1) here (O(10) for the area), so 1e-7 relative to the row is ample.
    const double kRelTol = 1e-7;
    RNG rng(5);
    const std::vector<std::pair<Ptr<Measurement>, int>> cases = {
        {SegmentLength::create(), 2},        {TriangleArea::create(), 3},        {PointLineDistance::create(), 3},
        {PointPlaneDistance::create(), 4},   {AngleBetweenSegments::create(3), 3}, {AngleBetweenSegments::create(4), 4},
        {PolylineLength::create(), 5},       {makePtr<UserLength>(), 2},         {makePtr<Height>(), 2}};
    for (const auto& c : cases)
        for (int trial = 0; trial < 5; ++trial)
        {
            const int M = c.second;
            Mat x(3 * M, 1, CV_64F);
            rng.fill(x, RNG::UNIFORM, -10, 10);
            double r;
            Mat g;
            ASSERT_EQ(MEASUREMENT_OK, c.first->evaluate(x.reshape(1, M), r, g)) << c.first->kind();
            const Mat numeric = su_test::numericJacobian(
                [&](const Mat& xx, Mat& y) {
                    double v;
                    const bool ok = c.first->value(xx.ptr<double>(), M, v) == MEASUREMENT_OK;
                    y = (Mat_<double>(1, 1) << v);
                    return ok;
                },
                x);
            EXPECT_TRUE(su_test::jacobianNear(g, numeric, kRelTol)) << c.first->kind() << " trial " << trial;
        }
}

TEST(StereoUncertainty_Measurement, defaultNumericGradientMatchesAnalytic)
{
    // Measurement::gradient's central differences (step kNumericStep = 1e-6 mm relative) against UserLength's
    // analytic gradient: the same truncation/rounding budget as above, 1e-7.
    const std::vector<Vec3d> X = {Vec3d(1, 2, 30), Vec3d(-3, 0.5, 28)};
    const std::vector<double> x = flat(X);
    double g[6], gn[6];
    ASSERT_EQ(MEASUREMENT_OK, UserLength().gradient(x.data(), 2, g));
    ASSERT_EQ(MEASUREMENT_OK, UserLength().Measurement::gradient(x.data(), 2, gn));
    for (int i = 0; i < 6; ++i)
        EXPECT_NEAR(g[i], gn[i], 1e-7) << i;
}

// ---- degenerate configurations: one test each ---------------------------------------------------------

//! value() and gradient() statuses at points, and what degeneracy() says.
void expectDegenerate(const Measurement& m, const std::vector<Vec3d>& X, bool valueDefined, const std::string& reason)
{
    const std::vector<double> x = flat(X);
    const int M = (int)X.size();
    double r = -1;
    std::vector<double> g(3 * M, -1);
    EXPECT_EQ(valueDefined ? MEASUREMENT_OK : MEASUREMENT_DEGENERATE, m.value(x.data(), M, r)) << m.kind();
    if (valueDefined)
    {
        EXPECT_TRUE(std::isfinite(r)) << m.kind();
    }
    EXPECT_EQ(MEASUREMENT_DEGENERATE, m.gradient(x.data(), M, g.data())) << m.kind();
    const String why = m.degeneracy(x.data(), M);
    EXPECT_NE(std::string::npos, why.find(reason)) << m.kind() << ": '" << why << "'";
}

TEST(StereoUncertainty_Measurement, zeroLengthSegmentIsDegenerate)
{
    expectDegenerate(*SegmentLength::create(), {Vec3d(1, 2, 3), Vec3d(1, 2, 3)}, true, "points 1 and 2 coincide");
}

TEST(StereoUncertainty_Measurement, zeroAreaTriangleIsDegenerate)
{
    expectDegenerate(*TriangleArea::create(), {Vec3d(0, 0, 1), Vec3d(1, 1, 1), Vec3d(3, 3, 1)}, true, "collinear");
}

TEST(StereoUncertainty_Measurement, lineThroughCoincidentPointsIsDegenerate)
{
    expectDegenerate(*PointLineDistance::create(), {Vec3d(0, 1, 10), Vec3d(2, 0, 10), Vec3d(2, 0, 10)}, false,
                     "points 2 and 3 coincide");
}

TEST(StereoUncertainty_Measurement, pointOnTheLineIsDegenerate)
{
    expectDegenerate(*PointLineDistance::create(), {Vec3d(1, 1, 10), Vec3d(0, 0, 10), Vec3d(2, 2, 10)}, true,
                     "on the line");
}

TEST(StereoUncertainty_Measurement, collinearPlanePointsAreDegenerate)
{
    expectDegenerate(*PointPlaneDistance::create(), {Vec3d(0, 5, 10), Vec3d(0, 0, 10), Vec3d(1, 0, 10), Vec3d(4, 0, 10)},
                     false, "collinear");
}

TEST(StereoUncertainty_Measurement, pointOnThePlaneIsDegenerate)
{
    expectDegenerate(*PointPlaneDistance::create(), {Vec3d(0.3, 0.3, 10), Vec3d(0, 0, 10), Vec3d(1, 0, 10), Vec3d(0, 1, 10)},
                     true, "on the plane");
}

TEST(StereoUncertainty_Measurement, parallelSegmentsAngleIsDegenerate)
{
    expectDegenerate(*AngleBetweenSegments::create(4), {Vec3d(0, 0, 0), Vec3d(1, 1, 0), Vec3d(5, 0, 0), Vec3d(3, -2, 0)},
                     true, "parallel");
}

TEST(StereoUncertainty_Measurement, angleWithAZeroLengthSideIsDegenerate)
{
    expectDegenerate(*AngleBetweenSegments::create(3), {Vec3d(1, 0, 0), Vec3d(1, 0, 0), Vec3d(0, 1, 0)}, false,
                     "points 1 and 2 coincide");
}

TEST(StereoUncertainty_Measurement, polylineWithARepeatedVertexIsDegenerate)
{
    expectDegenerate(*PolylineLength::create(), {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(1, 0, 0), Vec3d(1, 1, 0)}, true,
                     "points 2 and 3 coincide");
}

TEST(StereoUncertainty_Measurement, wrongNumberOfPointsNamesTheArgument)
{
    double r;
    expectThrowMentioning([] { double v; SegmentLength::create()->evaluate(std::vector<Vec3d>(3), v); }, "points");
    expectThrowMentioning([] { double v; PolylineLength::create()->evaluate(std::vector<Vec3d>(1), v); }, "2 or more");
    EXPECT_EQ(MEASUREMENT_OK, PolylineLength::create()->evaluate(std::vector<Vec3d>{Vec3d(0, 0, 0), Vec3d(1, 0, 0)}, r));
    expectThrowMentioning([] { AngleBetweenSegments::create(5); }, "numPoints");
    expectThrowMentioning([] { createMeasurement("volume"); }, "point-plane");
}

// ---- interval arithmetic ------------------------------------------------------------------------------

TEST(StereoUncertainty_IntervalArithmetic, operationsEncloseEverySampledValue)
{
    // The fundamental property: f(x, y) lies in F(X, Y) for x in X, y in Y. 200 random interval pairs, 50
    // samples each (including the end points), for every operation.
    RNG rng(11);
    auto randomInterval = [&](double lo, double hi) {
        const double a = rng.uniform(lo, hi), b = rng.uniform(lo, hi);
        return ia::Interval(std::min(a, b), std::max(a, b));
    };
    auto sample = [&](const ia::Interval& I, int i) { return i == 0 ? I.lower : i == 1 ? I.upper : rng.uniform(I.lower, I.upper); };
    for (int t = 0; t < 200; ++t)
    {
        const ia::Interval X = randomInterval(-3, 3), Y = randomInterval(-3, 3), Yp = randomInterval(0, 3);
        const ia::Interval S = X + Y, D = X - Y, Pm = X * Y, Q = X / Y, X2 = ia::sqr(X), R = ia::sqrt(X), A = ia::abs(X);
        const ia::Interval C = ia::acos(ia::Interval(std::max(-1.0, X.lower / 3), std::min(1.0, X.upper / 3)));
        const ia::Interval T = ia::atan2(Yp, X);
        for (int i = 0; i < 50; ++i)
        {
            const double x = sample(X, i), y = sample(Y, i), yp = sample(Yp, i);
            EXPECT_TRUE(S.contains(x + y));
            EXPECT_TRUE(D.contains(x - y));
            EXPECT_TRUE(Pm.contains(x * y));
            if (!(Y.lower <= 0 && Y.upper >= 0))
            {
                EXPECT_TRUE(Q.contains(x / y));
            }
            EXPECT_TRUE(X2.contains(x * x));
            if (x >= 0)
            {
                EXPECT_TRUE(R.contains(std::sqrt(x)));
            }
            EXPECT_TRUE(A.contains(std::abs(x)));
            EXPECT_TRUE(C.contains(std::acos(std::max(-1.0, std::min(1.0, x / 3)))));
            if (!(yp == 0 && x == 0))
            {
                EXPECT_TRUE(T.contains(std::atan2(yp, x)));
            }
        }
    }
}

TEST(StereoUncertainty_IntervalArithmetic, specialCases)
{
    // Division by an interval containing 0 has no finite enclosure.
    EXPECT_FALSE((ia::Interval(1, 2) / ia::Interval(-1, 1)).isBounded());
    // sqr is exact (no dependency problem) where x * x is not: [-1, 2]^2 = [0, 4], [-1, 2] * [-1, 2] = [-2, 4].
    EXPECT_EQ(0.0, ia::sqr(ia::Interval(-1, 2)).lower);
    EXPECT_GT(-1.9, (ia::Interval(-1, 2) * ia::Interval(-1, 2)).lower);
    // The dependency problem, and what affine forms do about it: x - x over x in [0, 1].
    ia::AffineForm x(0.5);
    x.coeffs = {0.5};
    EXPECT_NEAR(1.0, (x.range() - x.range()).upper, 4e-15);  // interval arithmetic: [-1, 1] (plus the outward ulps)
    EXPECT_GE(1e-15, (x - x).range().width());              // affine forms: exactly 0 (up to rounding)
    // The box containing the origin gives every angle; one on the negative x axis gives pi.
    EXPECT_NEAR(CV_PI, ia::atan2(ia::Interval(0, 1), ia::Interval(-1, 1)).upper, 1e-15);
    EXPECT_NEAR(CV_PI, ia::atan2(ia::Interval(-0.0, 0.0), ia::Interval(-2, -1)).lower, 1e-15);
    expectThrowMentioning([] { ia::Interval(2, 1); }, "lower must be <= upper");
    expectThrowMentioning([] { ia::atan2(ia::Interval(-1, 1), ia::Interval(1, 2)); }, "y must be >= 0");
}

TEST(StereoUncertainty_IntervalArithmetic, everyMeasurementEnclosesItsValuesOverABox)
{
    // Measurement::intervalValue of every built-in on random affine boxes (coordinates c + A e, e in [-1, 1]^k,
    // A a random 3M x k matrix with entries of 0.05-0.2 mm, so the points move by ~1 mm around a configuration of
    // 10 mm): r at 500 random e of the box (and at its centre) lies inside the enclosure. The enclosure is
    // rigorous, so no tolerance.
    RNG rng(23);
    const std::vector<std::pair<Ptr<Measurement>, int>> cases = {
        {SegmentLength::create(), 2},      {TriangleArea::create(), 3},          {PointLineDistance::create(), 3},
        {PointPlaneDistance::create(), 4}, {AngleBetweenSegments::create(3), 3}, {AngleBetweenSegments::create(4), 4},
        {PolylineLength::create(), 4}};
    for (const auto& c : cases)
        for (int trial = 0; trial < 10; ++trial)
        {
            const int M = c.second, n = 3 * M, k = n;
            const double scale = trial < 5 ? 0.05 : 0.2;
            std::vector<ia::AffineForm> coords(n);
            Mat A(n, k, CV_64F);
            rng.fill(A, RNG::NORMAL, 0, scale);
            for (int i = 0; i < n; ++i)
            {
                coords[i].center = rng.uniform(-10.0, 10.0);
                coords[i].coeffs.assign(A.ptr<double>(i), A.ptr<double>(i) + k);
            }
            ia::Interval I;
            const int st = c.first->intervalValue(coords.data(), M, I);
            ASSERT_TRUE(st == MEASUREMENT_OK || st == MEASUREMENT_UNBOUNDED) << c.first->kind();
            std::vector<double> y(n);
            for (int s = 0; s <= 500; ++s)
            {
                for (int i = 0; i < n; ++i)
                {
                    y[i] = coords[i].center;
                    for (int j = 0; s > 0 && j < k; ++j)
                        y[i] += A.at<double>(i, j) * rng.uniform(-1.0, 1.0);
                }
                double r;
                if (c.first->value(y.data(), M, r) == MEASUREMENT_OK)
                {
                    EXPECT_TRUE(I.contains(r)) << c.first->kind() << " trial " << trial << ": " << r << " not in ["
                                               << I.lower << ", " << I.upper << "]";
                }
            }
        }
}

// ---- the exact range over an ellipsoid ----------------------------------------------------------------

/** The ellipsoid range is the range: r at `samples` random points of the ellipsoid's surface (where the
extremes are unless r folds inside) stays inside [lower, upper] up to Newton's stopping test (1e-9 of the width),
and comes within `reach` of the width of the upper end (and of the lower end when `lowerOnSurface`). */
void expectEllipsoidRangeIsTheRange(const Measurement& m, int M, const MeasurementUncertainty& el, int samples,
                                    double reach, bool lowerOnSurface = true)
{
    const int n = 3 * M;
    Mat values, vectors;
    cv::eigen(el.points.covariance, values, vectors);
    RNG rng(17);
    const double rho = std::sqrt(el.regionQuantile);
    double smin = 1e300, smax = -1e300;
    std::vector<double> y(n);
    for (int s = 0; s < samples; ++s)
    {
        Mat w(n, 1, CV_64F);
        rng.fill(w, RNG::NORMAL, 0, 1);
        w *= rho / cv::norm(w);
        for (int i = 0; i < n; ++i)
        {
            y[i] = el.points.mean.at<double>(i / 3, i % 3);
            for (int j = 0; j < n; ++j)
                y[i] += vectors.at<double>(j, i) * std::sqrt(std::max(0.0, values.at<double>(j))) * w.at<double>(j);
        }
        double r;
        ASSERT_EQ(MEASUREMENT_OK, m.value(y.data(), M, r));
        smin = std::min(smin, r);
        smax = std::max(smax, r);
    }
    const double tol = 1e-9 * el.interval.width();
    EXPECT_GE(smin, el.interval.lower - tol) << m.kind();
    EXPECT_LE(smax, el.interval.upper + tol) << m.kind();
    if (lowerOnSurface)
    {
        EXPECT_LE(smin, el.interval.lower + reach * el.interval.width()) << m.kind();
    }
    EXPECT_GE(smax, el.interval.upper - reach * el.interval.width()) << m.kind();
}

TEST(StereoUncertainty_EllipsoidRange, segmentRangeMatchesSampledExtremes)
{
    // The secular-equation solution on the paper endoscope: the x-segment at z = 40 mm is the "hard case" (by
    // symmetry the difference of the end points has no component along x on the largest, depth, direction:
    // the maximum is reached by depth errors, not by stretching along x); z = 15 mm is a regular case. 2e4
    // surface samples of the 6-D sphere come within 5% of the width of both ends (observed <= 2.7%: random
    // directions are ~0.1 rad from the extreme one in 5 angles).
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    const Ptr<ErrorPropagator> ut = UnscentedPropagator::create();
    for (const std::vector<Vec3d>& X : {xSegment(40, 1), xSegment(15, 1), zSegment(15, 1)})
    {
        const MeasurementUncertainty el = estimateWith(ut, ANALYSIS_ELLIPSOID, tri, SegmentLength::create(), X, e);
        ASSERT_EQ(MEASUREMENT_OK, el.status);
        expectEllipsoidRangeIsTheRange(*SegmentLength::create(), 2, el, 20000, 0.05);
    }
}

TEST(StereoUncertainty_EllipsoidRange, genericOptimizerMatchesExactSegmentRange)
{
    // The same r through the two routes: SegmentLength (secular equation, exact) and UserLength (multi-start
    // projected Newton). Paper endoscope, x-segment at z = 40 mm (strongly non-linear: the largest length
    // comes from the depth errors, not from stretching along x) and the z-segment at 10 mm. Newton converges
    // to ~1e-14; 1e-9 relative leaves room for the conditioning of the KKT system.
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    const Ptr<ErrorPropagator> ut = UnscentedPropagator::create();
    for (const std::vector<Vec3d>& X : {xSegment(40, 1), zSegment(10, 1), xSegment(15, 1)})
    {
        const MeasurementUncertainty a = estimateWith(ut, ANALYSIS_ELLIPSOID, tri, SegmentLength::create(), X, e);
        const MeasurementUncertainty b = estimateWith(ut, ANALYSIS_ELLIPSOID, tri, makePtr<UserLength>(), X, e);
        ASSERT_EQ(MEASUREMENT_OK, a.status);
        ASSERT_EQ(MEASUREMENT_OK, b.status);
        EXPECT_NEAR(a.interval.lower, b.interval.lower, 1e-9 * a.interval.upper) << X[0];
        EXPECT_NEAR(a.interval.upper, b.interval.upper, 1e-9 * a.interval.upper) << X[0];
    }
}

TEST(StereoUncertainty_EllipsoidRange, xSegmentRangeIsFiniteAndBracketedFromTenToFortyMillimetres)
{
    // The paper's x-segment (1 mm, sigma_p = 0.3 px) on the endoscope every 2.5 mm from z = 10 to 40 mm, UT points.
    // At 32.5 and 37.5 mm the top singular direction of D (the depth difference) had a'_1 = -0 exactly, and the
    // secular equation's hard case divided 0/0: the upper bound was NaN with status ok. Every bound must now be
    // finite, inside the UT + interval-analysis bound (the box contains the ellipsoid), and bracketed by what
    // r = |a + D w| (a = m2 - m1, D = B W, B y = y2 - y1, W W^T = Sigma_y) guarantees:
    // - lo <= r(m) (the centre is in the ball) and, r being convex, r(m) - rho sigma_c <= lo and
    //   hi >= r(m) + rho sigma_c, sigma_c = |W^T grad r(m)| (the linear bound);
    // - hi >= sqrt(r(m)^2 + rho^2 s_1^2), s_1^2 = lambda_max(B Sigma_y B^T) (the larger of w = -+ rho v_1, where
    //   the hard case puts its maximum);
    // - the UT's moments of r from the same sigma points (alpha = 1, beta = 0, kappa = 4: positive weights,
    //   w_c = w_m): r(m) <= E_UT[r] (Jensen), and E_UT[r]^2 + sigma_UT^2 = E_UT[r^2] = r(m)^2 + tr(B Sigma_y B^T)
    //   <= r(m)^2 + 3 s_1^2 <= hi^2 (rho^2 = chi2_6(0.9545) = 12.8 >= 3).
    // All exact up to rounding: 1e-12 of hi (the bisection resolves the root to the last bit, the eigen- and
    // singular-value decompositions are backward stable to ~1e-15).
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    const Ptr<ErrorPropagator> ut = UnscentedPropagator::create();
    const Ptr<Measurement> seg = SegmentLength::create();
    for (int step = 0; step <= 12; ++step)
    {
        const double z = 10 + 2.5 * step;
        const std::vector<Vec3d> X = xSegment(z, 1);
        const MeasurementUncertainty el = estimateWith(ut, ANALYSIS_ELLIPSOID, tri, seg, X, e);
        const MeasurementUncertainty ia = estimateWith(ut, ANALYSIS_INTERVAL, tri, seg, X, e);
        ASSERT_EQ(MEASUREMENT_OK, el.status) << "z = " << z;
        ASSERT_EQ(MEASUREMENT_OK, ia.status) << "z = " << z;
        const double lo = el.interval.lower, hi = el.interval.upper;
        ASSERT_TRUE(std::isfinite(lo) && std::isfinite(hi)) << "z = " << z << ": [" << lo << ", " << hi << "]";
        const double kRounding = 1e-12 * hi;
        EXPECT_GE(lo, ia.interval.lower - kRounding) << "z = " << z;
        EXPECT_LE(hi, ia.interval.upper + kRounding) << "z = " << z;

        const Mat m = el.points.mean.reshape(1, 1), Sigma = el.points.covariance;  // 1 x 6, 6 x 6
        Mat B = Mat::zeros(3, 6, CV_64F);
        for (int a = 0; a < 3; ++a)
        {
            B.at<double>(a, a) = -1;
            B.at<double>(a, 3 + a) = 1;
        }
        const Mat a = B * m.t(), BSB = B * Sigma * B.t();
        const double rm = cv::norm(a);
        Mat grad;
        cv::hconcat(-a.t() / rm, a.t() / rm, grad);
        const double sigmaC = std::sqrt(Mat(grad * Sigma * grad.t()).at<double>(0));
        Mat ev;
        cv::eigen(BSB, ev);
        const double s1sq = ev.at<double>(0), rho = std::sqrt(el.regionQuantile);
        EXPECT_LE(lo, rm + kRounding) << "z = " << z;
        EXPECT_GE(lo, rm - rho * sigmaC - kRounding) << "z = " << z;
        EXPECT_GE(hi, rm + rho * sigmaC - kRounding) << "z = " << z;
        EXPECT_GE(hi, std::sqrt(rm * rm + rho * rho * s1sq) - kRounding) << "z = " << z;
        EXPECT_LE(rm, el.mean + kRounding) << "z = " << z;
        EXPECT_LE(std::hypot(el.mean, el.sigma), hi + kRounding) << "z = " << z;
    }
}

TEST(StereoUncertainty_EllipsoidRange, hardCaseWithExactlyZeroTopComponentMatchesTheGenericOptimizer)
{
    // The failing configuration of the bug report: x-segment at z = 32.5 mm (and 37.5 mm, the other depth where
    // a'_1 came out as exactly -0), where the upper bound was NaN. It must be the true maximum, not just finite:
    // equal to the generic optimizer's on the same r (UserLength; 1e-9 relative as in
    // genericOptimizerMatchesExactSegmentRange) and reached by sampled surface points (2e4 samples within 5% of
    // the width, as in segmentRangeMatchesSampledExtremes).
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    const Ptr<ErrorPropagator> ut = UnscentedPropagator::create();
    for (double z : {32.5, 37.5})
    {
        const std::vector<Vec3d> X = xSegment(z, 1);
        const MeasurementUncertainty a = estimateWith(ut, ANALYSIS_ELLIPSOID, tri, SegmentLength::create(), X, e);
        const MeasurementUncertainty b = estimateWith(ut, ANALYSIS_ELLIPSOID, tri, makePtr<UserLength>(), X, e);
        ASSERT_EQ(MEASUREMENT_OK, a.status) << z;
        ASSERT_EQ(MEASUREMENT_OK, b.status) << z;
        ASSERT_TRUE(std::isfinite(a.interval.lower) && std::isfinite(a.interval.upper)) << z;
        EXPECT_NEAR(a.interval.lower, b.interval.lower, 1e-9 * b.interval.upper) << z;
        EXPECT_NEAR(a.interval.upper, b.interval.upper, 1e-9 * b.interval.upper) << z;
        expectEllipsoidRangeIsTheRange(*SegmentLength::create(), 2, a, 20000, 0.05);
    }
}

TEST(StereoUncertainty_EllipsoidRange, linearMeasurementGivesMeanPlusMinusZSigma)
{
    // For a linear r the range over the chi2_1(P) ellipsoid (degreesOfFreedom = 1) is E[r] -+ z_P sigma_r
    // exactly (max of a^T W w over |w| <= rho is rho |W^T a|), which is also the linearization interval: the
    // same numbers to rounding (1e-10 relative: the eigendecomposition and Newton's stopping test). Height has
    // no analytic gradient: this also runs the default numeric gradient through the generic optimizer.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const InputErrors e = isotropic(1.0);
    const Ptr<Triangulator> tri = Triangulator::create(rig, e.imagePointCov);
    const std::vector<Vec3d> X = {Vec3d(-30, 10, 1500), Vec3d(40, -20, 1800)};
    const Mat P = imagePointsOf(*rig, X);
    MeasurementPropagator::Params p;
    p.analysis = ANALYSIS_ELLIPSOID;
    p.degreesOfFreedom = 1;
    const Ptr<Measurement> h = makePtr<Height>();
    const MeasurementUncertainty ell =
        MeasurementPropagator::create(LinearizationPropagator::create(), p)->estimate(tri, h, P, e, pointMatrix(X));
    const MeasurementUncertainty lin =
        estimateMeasurementUncertainty(LinearizationPropagator::create(), tri, h, P, e, pointMatrix(X));
    ASSERT_EQ(MEASUREMENT_OK, ell.status);
    ASSERT_EQ(MEASUREMENT_OK, lin.status);
    EXPECT_NEAR(300.0, lin.trueValue, 1e-12);
    EXPECT_NEAR(lin.interval.lower, ell.interval.lower, 1e-10 * lin.sigma);
    EXPECT_NEAR(lin.interval.upper, ell.interval.upper, 1e-10 * lin.sigma);
    EXPECT_EQ(1, ell.regionDof);
    // A user's measurement has no interval evaluation: ANALYSIS_INTERVAL says so.
    p.analysis = ANALYSIS_INTERVAL;
    expectThrowMentioning([&] { MeasurementPropagator::create(LinearizationPropagator::create(), p)->estimate(tri, h, P, e); },
                          "intervalValue");
}

// ---- the paper's segment experiment (section 3, Fig. 8-10) ---------------------------------------------

//! Every method on one segment: MC (n samples), linearization, UT, both interval analyses, the ellipsoid range.
struct SegmentRun
{
    MeasurementUncertainty mc, lin, ut, iaLin, iaUt, ellUt;
};

SegmentRun runSegment(const Ptr<Triangulator>& tri, const std::vector<Vec3d>& X, const InputErrors& e, int n)
{
    const Ptr<Measurement> seg = SegmentLength::create();
    const Ptr<ErrorPropagator> lin = LinearizationPropagator::create(), ut = UnscentedPropagator::create();
    SegmentRun s;
    s.mc = estimateWith(monteCarlo(n), ANALYSIS_MOMENTS, tri, seg, X, e);
    s.lin = estimateWith(lin, ANALYSIS_MOMENTS, tri, seg, X, e);
    s.ut = estimateWith(ut, ANALYSIS_MOMENTS, tri, seg, X, e);
    s.iaLin = estimateWith(lin, ANALYSIS_INTERVAL, tri, seg, X, e);
    s.iaUt = estimateWith(ut, ANALYSIS_INTERVAL, tri, seg, X, e);
    s.ellUt = estimateWith(ut, ANALYSIS_ELLIPSOID, tri, seg, X, e);
    for (const MeasurementUncertainty* u : {&s.mc, &s.lin, &s.ut, &s.iaLin, &s.iaUt, &s.ellUt})
        CV_Assert(u->status == STATUS_OK);
    CV_Assert(s.mc.numFailed == 0);
    return s;
}

void printRun(const char* what, double z, const SegmentRun& s)
{
    std::cout << cv::format("%s z=%6.0f MC %.5f %.5f [%.5f, %.5f] short [%.5f, %.5f] skew %.3f+-%.3f | lin %.5f %.5f | "
                            "UT %.5f %.5f [%.5f, %.5f] | IA-lin [%.5f, %.5f] IA-UT [%.5f, %.5f] ell [%.5f, %.5f]\n",
                            what, z, s.mc.mean, s.mc.sigma, s.mc.interval.lower, s.mc.interval.upper,
                            s.mc.shortestInterval.lower, s.mc.shortestInterval.upper, s.mc.skewness, s.mc.stderrSkewness,
                            s.lin.mean, s.lin.sigma, s.ut.mean, s.ut.sigma, s.ut.interval.lower, s.ut.interval.upper,
                            s.iaLin.interval.lower, s.iaLin.interval.upper, s.iaUt.interval.lower, s.iaUt.interval.upper,
                            s.ellUt.interval.lower, s.ellUt.interval.upper);
}

/** What holds for every segment: the interval bounds of both interval analyses nearly coincide (within 1% of
the width; observed <= 0.3%), contain the Monte Carlo percentile interval (to its standard errors) and the
ellipsoid range, which is never wider (exactly: the box contains the ellipsoid); the ellipsoid range contains
the MC interval too. */
void checkIntervalRelations(const SegmentRun& s, const std::string& where)
{
    const Interval &a = s.iaLin.interval, &b = s.iaUt.interval, &m = s.mc.interval, &el = s.ellUt.interval;
    const double kNearlySame = 0.01;  // of the width
    EXPECT_NEAR(a.lower, b.lower, kNearlySame * b.width()) << where;
    EXPECT_NEAR(a.upper, b.upper, kNearlySame * b.width()) << where;
    for (const Interval* ia : {&a, &b})
    {
        EXPECT_LE(ia->lower, m.lower + kSe * s.mc.stderrLower) << where;
        EXPECT_GE(ia->upper, m.upper - kSe * s.mc.stderrUpper) << where;
    }
    const double kRounding = 1e-12 * b.upper;
    EXPECT_GE(el.lower, b.lower - kRounding) << where;
    EXPECT_LE(el.upper, b.upper + kRounding) << where;
    EXPECT_LE(el.lower, m.lower + kSe * s.mc.stderrLower) << where;
    EXPECT_GE(el.upper, m.upper - kSe * s.mc.stderrUpper) << where;
    EXPECT_LE(s.mc.shortestInterval.width(), m.width() + 1e-12) << where;  // the shortest is the shortest
}

TEST(StereoUncertainty_MeasurementPropagator, paperSegmentExperimentOnEndoscope)
{
    // Section 3, Fig. 8-9: r = 1 mm, sigma_p = 0.3 px, P = 0.9545, Monte Carlo 2e4 samples (the paper: 1e5; the
    // full sweep is DISABLED_paperSegmentTable). z = 10, 25, 40 mm.
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    const int n = 20000;
    const double zs[3] = {10, 25, 40};
    SegmentRun xs[3], zsr[3];
    for (int i = 0; i < 3; ++i)
    {
        xs[i] = runSegment(tri, xSegment(zs[i], 1), e, n);
        zsr[i] = runSegment(tri, zSegment(zs[i], 1), e, n);
        printRun("x", zs[i], xs[i]);
        printRun("z", zs[i], zsr[i]);
    }
    for (int i = 0; i < 3; ++i)
    {
        const std::string at = " at z = " + std::to_string((int)zs[i]);
        const SegmentRun &x = xs[i], &z = zsr[i];
        // x-segment: skewed (observed 0.24, 2.4, 1.8; s.e. ~0.02-0.06) and biased upwards (E[r] > 1 mm).
        EXPECT_GT(x.mc.skewness - kSe * x.mc.stderrSkewness, 0.1) << "x-segment skewness" << at;
        EXPECT_GT(x.mc.bias - kSe * x.mc.stderrMean, 0.0) << "x-segment bias" << at;
        // Linearization's sigma is wrong for the x-segment: off by more than 5% (observed -10%, -86%, -95%).
        EXPECT_GT(std::abs(x.lin.sigma - x.mc.sigma), 0.05 * x.mc.sigma + kSe * x.mc.stderrSigma) << at;
        // The UT gets E[r] and sigma_r close to Monte Carlo: E[r] within 2% of sigma_MC... see the claims below.
        // x: observed E[r] differences 1e-5, 2e-4, 0.014 mm (0.3%, 0.3%, 4% of sigma); sigma +0.4%, +6%, +15%.
        // z: E[r] 6e-5, 4e-3, 0.07 mm; sigma +0.1%, +0.4%, -14%. Claims: E[r] within 0.25 sigma, sigma within 20%.
        for (const SegmentRun* s : {&x, &z})
        {
            EXPECT_LE(std::abs(s->ut.mean - s->mc.mean), 0.25 * s->mc.sigma + kSe * s->mc.stderrMean) << at;
            EXPECT_LE(std::abs(s->ut.sigma - s->mc.sigma), 0.2 * s->mc.sigma + kSe * s->mc.stderrSigma) << at;
            checkIntervalRelations(*s, (s == &x ? "x-segment" : "z-segment") + at);
        }
        // Near z = 10 the UT is much closer than that: within 1% for both.
        if (i == 0)
        {
            for (const SegmentRun* s : {&x, &z})
                EXPECT_LE(std::abs(s->ut.sigma - s->mc.sigma), 0.01 * s->mc.sigma + kSe * s->mc.stderrSigma);
        }
    }
    // The x-segment's bias grows with z (observed 0.0014, 0.054, 0.29 mm), each step by many standard errors.
    for (int i = 0; i + 1 < 3; ++i)
        EXPECT_GT(xs[i + 1].mc.bias - xs[i].mc.bias, kSe * std::hypot(xs[i + 1].mc.stderrMean, xs[i].mc.stderrMean));
    // The z-segment is near normal up to z = 25 mm (|skewness| below 0.1, observed 0.02 and 0.04 with s.e. 0.02)
    // and clearly skewed at 40 mm (observed 0.64), where the end points' depth intervals overlap.
    for (int i = 0; i < 2; ++i)
        EXPECT_LT(std::abs(zsr[i].mc.skewness), 0.1 + kSe * zsr[i].mc.stderrSkewness) << zs[i];
    EXPECT_GT(zsr[2].mc.skewness - kSe * zsr[2].mc.stderrSkewness, 0.3);
    // ... and there linearization's sigma is right (within 1%) while the segment is near normal.
    for (int i = 0; i < 2; ++i)
        EXPECT_LE(std::abs(zsr[i].lin.sigma - zsr[i].mc.sigma), 0.01 * zsr[i].mc.sigma + kSe * zsr[i].mc.stderrSigma);
}

TEST(StereoUncertainty_MeasurementPropagator, kappaMovesSigmaButNotTheIntervalBounds)
{
    // Fig. 10: kappa from 0 to 8. The UT's sigma_r of the x-segment at z = 25 mm moves by tens of percent
    // (observed 0.057 -> 0.093 mm, +63%), its UT + interval analysis bounds by well under 1% (observed < 0.02%).
    // Deterministic (no Monte Carlo): the thresholds are the claims.
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    for (const std::vector<Vec3d>& X : {xSegment(25, 1), zSegment(40, 1)})
    {
        double smin = 1e300, smax = 0, lo[2] = {1e300, -1e300}, hi[2] = {1e300, -1e300};
        for (double kappa : {0.0, 2.0, 4.0, 6.0, 8.0})
        {
            UnscentedPropagator::Params up;
            up.kappa = kappa;
            const Ptr<ErrorPropagator> ut = UnscentedPropagator::create(up);
            const MeasurementUncertainty m = estimateWith(ut, ANALYSIS_MOMENTS, tri, SegmentLength::create(), X, e);
            const MeasurementUncertainty iv = estimateWith(ut, ANALYSIS_INTERVAL, tri, SegmentLength::create(), X, e);
            ASSERT_EQ(STATUS_OK, m.status);
            ASSERT_EQ(STATUS_OK, iv.status);
            smin = std::min(smin, m.sigma);
            smax = std::max(smax, m.sigma);
            lo[0] = std::min(lo[0], iv.interval.lower);
            lo[1] = std::max(lo[1], iv.interval.lower);
            hi[0] = std::min(hi[0], iv.interval.upper);
            hi[1] = std::max(hi[1], iv.interval.upper);
        }
        std::cout << cv::format("kappa 0..8 at %s: sigma %.5f..%.5f, lower %.6f..%.6f, upper %.6f..%.6f\n",
                                X[0][0] != 0 ? "x-segment" : "z-segment", smin, smax, lo[0], lo[1], hi[0], hi[1]);
        EXPECT_GT(smax / smin - 1, 0.1);  // observed +63% (x) and +19% (z)
        EXPECT_LT(hi[1] - hi[0], 0.01 * hi[0]);
        EXPECT_LT(lo[1] - lo[0], 0.01 * hi[0]);
    }
}

TEST(StereoUncertainty_MeasurementPropagator, paperSegmentExperimentOnRig)
{
    // The same on paper-rig (sigma_p = 1 px): x-segments of 10 mm and z-segments of 100 mm at z = 1000 and
    // 3000 mm (all four at 1000, 2000, 3000 in DISABLED_paperSegmentTable), 1e4 samples.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const InputErrors e = isotropic(1.0);
    const Ptr<Triangulator> tri = Triangulator::create(rig, e.imagePointCov);
    for (double z : {1000.0, 3000.0})
    {
        const SegmentRun x = runSegment(tri, xSegment(z, 10), e, 10000), zz = runSegment(tri, zSegment(z, 100), e, 10000);
        printRun("x10", z, x);
        printRun("z100", z, zz);
        const std::string at = " at z = " + std::to_string((int)z);
        checkIntervalRelations(x, "x-segment 10 mm" + at);
        checkIntervalRelations(zz, "z-segment 100 mm" + at);
        // The 10 mm x-segment (point errors of 0.3-15 mm): skewed (observed 1.7, 1.4), biased (0.29, 11 mm), and
        // linearization's sigma far off (observed -33%, -91%); the UT's E[r] within 0.25 sigma (observed 0.2%, 13%).
        EXPECT_GT(x.mc.skewness - kSe * x.mc.stderrSkewness, 0.5) << at;
        EXPECT_GT(x.mc.bias - kSe * x.mc.stderrMean, 0.0) << at;
        EXPECT_GT(std::abs(x.lin.sigma - x.mc.sigma), 0.2 * x.mc.sigma) << at;
        EXPECT_LE(std::abs(x.ut.mean - x.mc.mean), 0.25 * x.mc.sigma + kSe * x.mc.stderrMean) << at;
        // The 100 mm z-segment is near normal at both distances (observed skewness 0.047 +- 0.025 at both; 0.016
        // and 0.013 +- 0.018 with 2e4 samples) and both methods get sigma within 1% (observed <= 0.6%, 1 s.e.).
        EXPECT_LT(std::abs(zz.mc.skewness), 0.1 + kSe * zz.mc.stderrSkewness) << at;
        for (const MeasurementUncertainty* u : {&zz.lin, &zz.ut})
            EXPECT_LE(std::abs(u->sigma - zz.mc.sigma), 0.01 * zz.mc.sigma + kSe * zz.mc.stderrSigma) << at;
    }
}

// ---- other measurements against Monte Carlo ------------------------------------------------------------

/** A measurement in a near-linear regime on the endoscope at z ~ 15 mm (sigma_p = 0.3 px, shapes of a few mm):
UT's E[r] and sigma_r within 2% of Monte Carlo's (1e4 samples; 2% is the UT's claimed accuracy there, observed
<= 1%) plus 4 standard errors; linearization's sigma within 5%; the interval analyses contain the MC interval
and the ellipsoid range. */
void checkAgainstMonteCarlo(const Ptr<Measurement>& m, const std::vector<Vec3d>& X)
{
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    const Ptr<ErrorPropagator> lin = LinearizationPropagator::create(), ut = UnscentedPropagator::create();
    const MeasurementUncertainty mc = estimateWith(monteCarlo(10000), ANALYSIS_MOMENTS, tri, m, X, e);
    const MeasurementUncertainty l = estimateWith(lin, ANALYSIS_MOMENTS, tri, m, X, e);
    const MeasurementUncertainty u = estimateWith(ut, ANALYSIS_MOMENTS, tri, m, X, e);
    const MeasurementUncertainty iv = estimateWith(ut, ANALYSIS_INTERVAL, tri, m, X, e);
    const MeasurementUncertainty el = estimateWith(ut, ANALYSIS_ELLIPSOID, tri, m, X, e);
    for (const MeasurementUncertainty* r : {&mc, &l, &u, &iv, &el})
        ASSERT_EQ(STATUS_OK, r->status) << m->kind();
    std::cout << cv::format("%s: true %.6f | MC %.6f %.6f [%.6f, %.6f] skew %.3f | lin %.6f | UT %.6f %.6f | IA-UT [%.6f, "
                            "%.6f] ell [%.6f, %.6f]\n",
                            m->kind().c_str(), mc.trueValue, mc.mean, mc.sigma, mc.interval.lower, mc.interval.upper,
                            mc.skewness, l.sigma, u.mean, u.sigma, iv.interval.lower, iv.interval.upper, el.interval.lower,
                            el.interval.upper);
    EXPECT_EQ(0, mc.numFailed);
    EXPECT_LE(std::abs(u.mean - mc.mean), 0.02 * mc.sigma + kSe * mc.stderrMean) << m->kind();
    EXPECT_LE(std::abs(u.sigma - mc.sigma), 0.02 * mc.sigma + kSe * mc.stderrSigma) << m->kind();
    EXPECT_LE(std::abs(l.sigma - mc.sigma), 0.05 * mc.sigma + kSe * mc.stderrSigma) << m->kind();
    EXPECT_LE(iv.interval.lower, mc.interval.lower + kSe * mc.stderrLower) << m->kind();
    EXPECT_GE(iv.interval.upper, mc.interval.upper - kSe * mc.stderrUpper) << m->kind();
    EXPECT_LE(el.interval.lower, mc.interval.lower + kSe * mc.stderrLower) << m->kind();
    EXPECT_GE(el.interval.upper, mc.interval.upper - kSe * mc.stderrUpper) << m->kind();
    EXPECT_GE(el.interval.lower, iv.interval.lower - 1e-12 * std::abs(iv.interval.upper)) << m->kind();
    EXPECT_LE(el.interval.upper, iv.interval.upper + 1e-12 * std::abs(iv.interval.upper)) << m->kind();

    // r at 4000 points of the ellipsoid's surface reaches within 10% of the width of both ends (the extremes are
    // smooth, so random directions of the 3M-dimensional sphere come near them; observed within a few %).
    expectEllipsoidRangeIsTheRange(*m, (int)X.size(), el, 4000, 0.1);
}

TEST(StereoUncertainty_MeasurementPropagator, triangleAreaAgreesWithMonteCarlo)
{
    checkAgainstMonteCarlo(TriangleArea::create(), {Vec3d(-1.5, -1, 15), Vec3d(1.5, -0.5, 15.5), Vec3d(0, 1.5, 14.5)});
}

TEST(StereoUncertainty_MeasurementPropagator, pointPlaneDistanceAgreesWithMonteCarlo)
{
    checkAgainstMonteCarlo(PointPlaneDistance::create(),
                           {Vec3d(0.2, 0.1, 12), Vec3d(-2, -1.5, 16), Vec3d(2, -1.5, 16), Vec3d(0, 2, 16)});
}

TEST(StereoUncertainty_MeasurementPropagator, angleAgreesWithMonteCarlo)
{
    checkAgainstMonteCarlo(AngleBetweenSegments::create(3), {Vec3d(-2, 1, 14), Vec3d(0, -1, 15), Vec3d(2, 1, 16)});
}

// ---- calibration error: the stacked problem -----------------------------------------------------------

TEST(StereoUncertainty_MeasurementPropagator, calibrationErrorCorrelatesTheEndPoints)
{
    // A 100 mm z-segment on paper-rig with calibration error: the end points' depth errors are positively
    // correlated through k (both depths scale together), so sigma_r is smaller than with the two points treated
    // as independent (each with its own calibration error: the 6x6 covariance with its off-diagonal blocks
    // zeroed). Monte Carlo (1e4) shows the joint value (observed 2.446 +- 0.017 mm at z = 1000 vs 3.006
    // independent, -19%; 9.61 +- 0.07 vs 11.26 at 2000): linearization and the UT within 1% of it (observed
    // 2.459 and 9.675: 0.6% and 0.7%, within 1 s.e.), the independent value more than 10% above it.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    InputErrors e = isotropic(1.0);
    e.paramCov = su_test::rigCalibrationCov(*rig);
    const Ptr<Triangulator> tri = Triangulator::create(rig, e.imagePointCov);
    const Ptr<Measurement> seg = SegmentLength::create();
    for (double z : {1000.0, 2000.0})
    {
        const std::vector<Vec3d> X = zSegment(z, 100);
        const Mat P = imagePointsOf(*rig, X);
        const MeasurementUncertainty mc = estimateWith(monteCarlo(10000), ANALYSIS_MOMENTS, tri, seg, X, e);
        ASSERT_EQ(STATUS_OK, mc.status);
        const PointSetUncertainty pts = LinearizationPropagator::create()->propagatePoints(tri, P, e, pointMatrix(X));
        Mat C = pts.covariance.clone();
        C(Rect(3, 0, 3, 3)).setTo(0);
        C(Rect(0, 3, 3, 3)).setTo(0);
        double r;
        Mat g;
        ASSERT_EQ(MEASUREMENT_OK, seg->evaluate(pointMatrix(X), r, g));
        const double independent = std::sqrt(Mat(g * C * g.t()).at<double>(0));
        std::cout << cv::format("calibration error, z-segment 100 mm at z = %.0f: MC sigma %.4f +- %.4f, independent %.4f\n",
                                z, mc.sigma, mc.stderrSigma, independent);
        EXPECT_GT(independent - mc.sigma, 0.1 * mc.sigma + kSe * mc.stderrSigma) << z;
        for (const Ptr<ErrorPropagator>& prop : {Ptr<ErrorPropagator>(LinearizationPropagator::create()),
                                                 Ptr<ErrorPropagator>(UnscentedPropagator::create())})
        {
            const MeasurementUncertainty u = estimateWith(prop, ANALYSIS_MOMENTS, tri, seg, X, e);
            ASSERT_EQ(STATUS_OK, u.status);
            EXPECT_LE(std::abs(u.sigma - mc.sigma), 0.01 * mc.sigma + kSe * mc.stderrSigma) << prop->getDefaultName() << z;
            EXPECT_LT(u.sigma, independent) << prop->getDefaultName() << z;
        }
    }
}

// ---- Monte Carlo extras, API contracts -----------------------------------------------------------------

TEST(StereoUncertainty_MeasurementPropagator, monteCarloExtrasAreConsistent)
{
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    MeasurementPropagator::Params p;
    p.histogramBins = 40;
    p.keepSamples = true;
    p.probability = 0.9;
    const std::vector<Vec3d> X = xSegment(30, 1);
    const MeasurementUncertainty u =
        MeasurementPropagator::create(monteCarlo(5000), p)->estimate(tri, SegmentLength::create(), imagePointsOf(*endo, X), e);
    ASSERT_EQ(STATUS_OK, u.status);
    EXPECT_EQ(5000, u.numSamples);
    ASSERT_EQ(5000 - u.numFailed, u.samples.rows);
    EXPECT_EQ(40, u.histogramCounts.cols);
    ASSERT_EQ(41, u.histogramEdges.cols);
    EXPECT_EQ(u.samples.rows, (int)cv::sum(u.histogramCounts)[0]);
    double mn, mx;
    cv::minMaxLoc(u.samples, &mn, &mx);
    EXPECT_EQ(mn, u.histogramEdges.at<double>(0));
    EXPECT_EQ(mx, u.histogramEdges.at<double>(40));
    // Coverage by construction: the percentile interval and the shortest one hold ~P of the samples (within the
    // rounding of P n to an integer and the interpolation: 2 samples).
    int inP = 0, inS = 0;
    for (int i = 0; i < u.samples.rows; ++i)
    {
        const double r = u.samples.at<double>(i);
        inP += u.interval.contains(r);
        inS += u.shortestInterval.contains(r);
    }
    EXPECT_NEAR(0.9 * u.samples.rows, inP, 2.0);
    EXPECT_NEAR(0.9 * u.samples.rows, inS, 2.0);
    EXPECT_EQ(0.9, u.interval.probability);
    // The skewed x-segment at 30 mm: the shortest interval is shorter and shifted to the left of the symmetric one.
    EXPECT_LT(u.shortestInterval.width(), u.interval.width());
    EXPECT_LT(u.shortestInterval.lower, u.interval.lower);
    EXPECT_GT(u.stderrShortestLower, 0.0);
    EXPECT_GT(u.stderrUpper, 0.0);
    // The bias is relative to the true value (T of the true image points without truePoints).
    EXPECT_NEAR(1.0, u.trueValue, 1e-8);
    EXPECT_NEAR(u.mean - u.trueValue, u.bias, 1e-15);
}

/** A user's own method, unknown to the module: linearization's estimate of g with the covariance scaled by 4
(as for an image noise twice as large). MeasurementPropagator must use it through propagateFunction(). */
class DoubledSigmaPropagator CV_FINAL : public ErrorPropagator
{
public:
    static constexpr int kMethod = 100;
    int method() const CV_OVERRIDE { return kMethod; }
    FunctionUncertainty propagateFunction(const Ptr<Triangulator>& tri, InputArray imagePoints, const InputErrors& e,
                                          const PointFunction& g, const PropagationOptions& options) const CV_OVERRIDE
    {
        FunctionUncertainty u = lin_->propagateFunction(tri, imagePoints, e, g, options);
        u.method = kMethod;
        if (u.status == STATUS_OK)
            u.covariance *= 4;
        return u;
    }

private:
    Ptr<ErrorPropagator> lin_ = LinearizationPropagator::create();
};

//! g(y) = y_0, the first coordinate of n = 3M.
class FirstCoordinate CV_FINAL : public PointFunction
{
public:
    explicit FirstCoordinate(int n) : n_(n) {}
    int dims() const CV_OVERRIDE { return 1; }
    int value(const double* y, double* g) const CV_OVERRIDE
    {
        g[0] = y[0];
        return STATUS_OK;
    }
    int jacobian(const double*, double* J) const CV_OVERRIDE
    {
        std::fill(J, J + n_, 0.0);
        J[0] = 1;
        return STATUS_OK;
    }

private:
    int n_;
};

TEST(StereoUncertainty_MeasurementPropagator, usesAnyPropagatorAndNeverChangesItsParameters)
{
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    const std::vector<Vec3d> X = xSegment(20, 1);
    const Mat P = imagePointsOf(*endo, X);
    // A user's propagator: its moments, the normal interval of this object's P, and the region analyses.
    const Ptr<ErrorPropagator> mine = makePtr<DoubledSigmaPropagator>();
    const MeasurementUncertainty lin = estimateWith(LinearizationPropagator::create(), ANALYSIS_MOMENTS, tri,
                                                    SegmentLength::create(), X, e, 0.9);
    const MeasurementUncertainty u = estimateWith(mine, ANALYSIS_MOMENTS, tri, SegmentLength::create(), X, e, 0.9);
    ASSERT_EQ(MEASUREMENT_OK, u.status);
    EXPECT_EQ(DoubledSigmaPropagator::kMethod, u.method);
    EXPECT_EQ(lin.mean, u.mean);
    EXPECT_NEAR(2 * lin.sigma, u.sigma, 1e-15 * lin.sigma);
    EXPECT_NEAR(u.mean + normalQuantile(0.95) * u.sigma, u.interval.upper, 1e-12);
    for (int analysis : {ANALYSIS_INTERVAL, ANALYSIS_ELLIPSOID})
    {
        const MeasurementUncertainty r = estimateWith(mine, analysis, tri, SegmentLength::create(), X, e, 0.9);
        const MeasurementUncertainty rl = estimateWith(LinearizationPropagator::create(), analysis, tri,
                                                       SegmentLength::create(), X, e, 0.9);
        ASSERT_EQ(MEASUREMENT_OK, r.status) << analysis;
        EXPECT_EQ(DoubledSigmaPropagator::kMethod, r.points.method) << analysis;
        EXPECT_GT(r.interval.width(), 1.5 * rl.interval.width()) << analysis;  // twice the points' sigma
    }

    // Monte Carlo: the intervals have this object's P and the samples it needs, while the propagator the user
    // gave keeps its own parameters (P = 0.5, no samples) and is the one getPropagator() returns.
    MonteCarloPropagator::Params mp;
    mp.numSamples = 4000;
    mp.probability = 0.5;
    mp.keepSamples = false;
    const Ptr<MonteCarloPropagator> mc = MonteCarloPropagator::create(mp);
    MeasurementPropagator::Params params;
    params.probability = 0.9;
    params.keepSamples = true;  // the samples of r (this object's parameter), to count the coverage
    const Ptr<MeasurementPropagator> mp9 = MeasurementPropagator::create(mc, params);
    EXPECT_EQ(mc.get(), mp9->getPropagator().get());
    const PointSetUncertainty before = mc->propagatePoints(tri, P, e);
    const MeasurementUncertainty m = mp9->estimate(tri, SegmentLength::create(), P, e);
    ASSERT_EQ(MEASUREMENT_OK, m.status);
    EXPECT_EQ(0.9, m.interval.probability);
    ASSERT_EQ(4000 - m.numFailed, m.samples.rows);
    int inside = 0;
    for (int i = 0; i < m.samples.rows; ++i)
        inside += m.interval.contains(m.samples.at<double>(i));
    EXPECT_NEAR(0.9 * m.samples.rows, inside, 2.0);
    EXPECT_EQ(0.5, mc->getParams().probability);
    EXPECT_FALSE(mc->getParams().keepSamples);
    const PointSetUncertainty after = mc->propagatePoints(tri, P, e);
    EXPECT_EQ(0.5, after.monteCarlo.probability);
    EXPECT_TRUE(after.monteCarlo.samples.empty());
    EXPECT_EQ(0.0, cv::norm(before.monteCarlo.lower, after.monteCarlo.lower, NORM_INF));

    // propagateFunction() checks what it is asked for.
    PropagationOptions bad;
    bad.probability = 1.5;
    for (const Ptr<ErrorPropagator>& prop : {Ptr<ErrorPropagator>(mc), Ptr<ErrorPropagator>(LinearizationPropagator::create()),
                                            Ptr<ErrorPropagator>(UnscentedPropagator::create())})
        expectThrowMentioning([&] { prop->propagateFunction(tri, P, e, FirstCoordinate(6), bad); }, "options.probability");
}

//! r = 1e300 (x2 - x1): finite everywhere, but its variance (~1e600 sigma_x^2) overflows to infinity.
class HugeDifference CV_FINAL : public Measurement
{
public:
    int numPoints() const CV_OVERRIDE { return 2; }
    String kind() const CV_OVERRIDE { return "huge-difference"; }
    int value(const double* x, int, double& r) const CV_OVERRIDE
    {
        r = 1e300 * (x[3] - x[0]);
        return MEASUREMENT_OK;
    }
};

TEST(StereoUncertainty_MeasurementPropagator, nonFiniteResultIsReportedAsNotFinite)
{
    // Every r(y) and its gradient are finite, yet the variance of r (~1e600 times that of x2 - x1) overflows to
    // inf: no method may report that as STATUS_OK. Linearization and the UT, moments and both region analyses (which report r's moments
    // too), give MEASUREMENT_NOT_FINITE; a normal r on the same points stays ok.
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    const std::vector<Vec3d> X = xSegment(15, 1);
    const Ptr<Measurement> huge = makePtr<HugeDifference>();
    for (const Ptr<ErrorPropagator>& prop : {Ptr<ErrorPropagator>(LinearizationPropagator::create()),
                                            Ptr<ErrorPropagator>(UnscentedPropagator::create())})
    {
        for (int analysis : {ANALYSIS_MOMENTS, ANALYSIS_ELLIPSOID})
        {
            const MeasurementUncertainty u = estimateWith(prop, analysis, tri, huge, X, e);
            EXPECT_EQ(MEASUREMENT_NOT_FINITE, u.status) << prop->getDefaultName() << " analysis " << analysis;
            EXPECT_EQ(MEASUREMENT_OK, estimateWith(prop, analysis, tri, SegmentLength::create(), X, e).status);
        }
    }
    EXPECT_EQ("not_finite", measurementStatusName(MEASUREMENT_NOT_FINITE));
}

TEST(StereoUncertainty_MeasurementPropagator, badInputNamesTheArgument)
{
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    const Ptr<ErrorPropagator> lin = LinearizationPropagator::create();
    const std::vector<Vec3d> X3 = {Vec3d(0, 0, 15), Vec3d(1, 0, 15), Vec3d(0, 1, 15)};
    const Mat P3 = imagePointsOf(*endo, X3);
    // Wrong number of points for the kind.
    expectThrowMentioning([&] { estimateMeasurementUncertainty(lin, tri, SegmentLength::create(), P3, e); }, "imagePoints");
    expectThrowMentioning([&] { estimateMeasurementUncertainty(lin, tri, PointPlaneDistance::create(), P3, e); },
                          "takes 4 points");
    // Coincident true points: a zero-length segment (with or without truePoints).
    const std::vector<Vec3d> same = {Vec3d(0, 0, 15), Vec3d(0, 0, 15)};
    expectThrowMentioning([&] { estimateMeasurementUncertainty(lin, tri, SegmentLength::create(), imagePointsOf(*endo, same), e,
                                                               pointMatrix(same)); },
                          "truePoints: points 1 and 2 coincide");
    expectThrowMentioning([&] { estimateMeasurementUncertainty(lin, tri, SegmentLength::create(), imagePointsOf(*endo, same), e); },
                          "coincide");
    // Collinear plane points.
    const std::vector<Vec3d> flatPlane = {Vec3d(0, 1, 15), Vec3d(-1, 0, 15), Vec3d(0, 0, 15), Vec3d(1, 0, 15)};
    expectThrowMentioning([&] { estimateMeasurementUncertainty(lin, tri, PointPlaneDistance::create(), imagePointsOf(*endo, flatPlane),
                                                               e, pointMatrix(flatPlane)); },
                          "collinear");
    // P outside (0, 1).
    const std::vector<Vec3d> X2 = xSegment(15, 1);
    for (double P : {0.0, 1.0, -0.5, 1.5})
        expectThrowMentioning([&] { estimateMeasurementUncertainty(lin, tri, SegmentLength::create(), imagePointsOf(*endo, X2), e,
                                                                   noArray(), P); },
                              "probability");
    // Other contract violations.
    expectThrowMentioning([&] { estimateMeasurementUncertainty(lin, tri, Ptr<Measurement>(), imagePointsOf(*endo, X2), e); },
                          "measurement");
    expectThrowMentioning([&] { estimateMeasurementUncertainty(Ptr<ErrorPropagator>(), tri, SegmentLength::create(),
                                                               imagePointsOf(*endo, X2), e); },
                          "propagator");
    expectThrowMentioning([&] { estimateMeasurementUncertainty(lin, tri, SegmentLength::create(), imagePointsOf(*endo, X2), e,
                                                               noArray(), 0.9, 7); },
                          "params.analysis");
    expectThrowMentioning([&] { estimateMeasurementUncertainty(lin, tri, SegmentLength::create(), imagePointsOf(*endo, X2), e,
                                                               pointMatrix(X3)); },
                          "truePoints");
    MeasurementPropagator::Params p;
    p.histogramBins = 0;
    expectThrowMentioning([&] { MeasurementPropagator::create(lin, p); }, "params.histogramBins");
}

TEST(StereoUncertainty_MeasurementPropagator, regionsAndDecorrelationsOrderAsDocumented)
{
    // The marginal box is inside the exact-probability box, which is inside the circumscribed one (h: 2.00 <
    // 2.82 < 3.58 for d = 6, P = 0.9545), and interval arithmetic is monotone in its inputs: the intervals nest.
    // Both decorrelations give an enclosure of the ellipsoid range with the circumscribed box.
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    const std::vector<Vec3d> X = {Vec3d(-0.4, 0.1, 20), Vec3d(0.5, -0.2, 20.6)};
    const Mat P = imagePointsOf(*endo, X);
    const Ptr<ErrorPropagator> ut = UnscentedPropagator::create();
    MeasurementPropagator::Params p;
    p.analysis = ANALYSIS_ELLIPSOID;
    const MeasurementUncertainty el = MeasurementPropagator::create(ut, p)->estimate(tri, SegmentLength::create(), P, e);
    p.analysis = ANALYSIS_INTERVAL;
    Interval prev;
    for (int region : {REGION_MARGINAL_BOX, REGION_PROBABILITY_BOX, REGION_CIRCUMSCRIBED_BOX})
    {
        p.region = region;
        const MeasurementUncertainty u = MeasurementPropagator::create(ut, p)->estimate(tri, SegmentLength::create(), P, e);
        ASSERT_EQ(STATUS_OK, u.status);
        EXPECT_EQ(6, u.regionDof);
        if (region != REGION_MARGINAL_BOX)
        {
            EXPECT_LE(u.interval.lower, prev.lower);
            EXPECT_GE(u.interval.upper, prev.upper);
        }
        prev = u.interval;
    }
    EXPECT_NEAR(chiSquaredQuantile(0.9545, 6), MeasurementPropagator::create(ut, p)->estimate(tri, SegmentLength::create(), P, e).regionQuantile, 1e-12);
    p.decorrelation = DECORRELATION_PRINCIPAL_AXES;
    const MeasurementUncertainty pa = MeasurementPropagator::create(ut, p)->estimate(tri, SegmentLength::create(), P, e);
    ASSERT_EQ(STATUS_OK, pa.status);
    for (const Interval* I : {(const Interval*)&prev, &pa.interval})
    {
        EXPECT_LE(I->lower, el.interval.lower + 1e-12);
        EXPECT_GE(I->upper, el.interval.upper - 1e-12);
    }
}

// ---- the full sweeps of the report (10^5 samples, minutes): --gtest_also_run_disabled_tests ----------

TEST(StereoUncertainty_MeasurementPropagator, DISABLED_paperSegmentTable)
{
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const InputErrors e = isotropic(0.3);
    const Ptr<Triangulator> tri = Triangulator::create(endo, e.imagePointCov);
    for (double z = 10; z <= 40; z += 5)
    {
        const SegmentRun x = runSegment(tri, xSegment(z, 1), e, 100000), zz = runSegment(tri, zSegment(z, 1), e, 100000);
        printRun("endoscope x 1mm", z, x);
        printRun("endoscope z 1mm", z, zz);
        checkIntervalRelations(x, "x");
        checkIntervalRelations(zz, "z");
    }
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const InputErrors er = isotropic(1.0);
    const Ptr<Triangulator> trir = Triangulator::create(rig, er.imagePointCov);
    for (double len : {10.0, 100.0})
        for (double z : {1000.0, 2000.0, 3000.0})
        {
            const SegmentRun x = runSegment(trir, xSegment(z, len), er, 100000), zz = runSegment(trir, zSegment(z, len), er, 100000);
            printRun(len == 10 ? "rig x 10mm" : "rig x 100mm", z, x);
            printRun(len == 10 ? "rig z 10mm" : "rig z 100mm", z, zz);
            checkIntervalRelations(x, "x");
            checkIntervalRelations(zz, "z");
        }
}

}  // namespace
}  // namespace opencv_test
