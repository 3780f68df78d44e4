// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "test_precomp.hpp"

#include <boost/math/distributions/chi_squared.hpp>

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;

/** A user's own model: two affine ("orthographic") views p_i = A_i X + b_i. Triangulation with the reprojection
cost is then linear in p (and in b), so linearization and the unscented transform must give the exact
covariance. k = (b_0, b_1) (4 values, px): the only parameters, so that calibration error also stays linear. */
class AffineRig CV_FINAL : public ImageFormationModel
{
public:
    AffineRig(const Matx23d& A0, const Matx23d& A1, const Vec4d& b) : b_(b) { A_[0] = A0; A_[1] = A1; }
    int numViews() const CV_OVERRIDE { return 2; }
    Size imageSize(int) const CV_OVERRIDE { return Size(); }
    bool isInImage(int, const Point2d&) const CV_OVERRIDE { return true; }
    bool hasExplicitForward() const CV_OVERRIDE { return true; }
    int numParams() const CV_OVERRIDE { return 4; }
    std::vector<String> paramNames() const CV_OVERRIDE { return {"b0u", "b0v", "b1u", "b1v"}; }
    void getParams(OutputArray k) const CV_OVERRIDE { Mat(b_).copyTo(k); }
    Ptr<ImageFormationModel> withParams(InputArray k) const CV_OVERRIDE
    {
        Mat m = k.getMat();
        return makePtr<AffineRig>(A_[0], A_[1], Vec4d(m.at<double>(0), m.at<double>(1), m.at<double>(2), m.at<double>(3)));
    }
    int projectPoint(int view, const Vec3d& X, Vec2d& p, Matx23d* dX, double* dk) const CV_OVERRIDE
    {
        p = A_[view] * X + Vec2d(b_[2 * view], b_[2 * view + 1]);
        if (dX) *dX = A_[view];
        if (dk)
            for (int r = 0; r < 2; ++r)
                for (int j = 0; j < 4; ++j)
                    dk[r * 4 + j] = (j == 2 * view + r) ? 1.0 : 0.0;
        return STATUS_OK;
    }
    int backprojectPoint(int view, const Vec2d& p, Ray& ray, Matx<double, 6, 2>* dP, double* dk) const CV_OVERRIDE
    {
        // The ray: the line {X : A X + b = p}, direction the null vector of A, origin the point of that line
        // nearest the origin moved 1e4 back along the direction (so every test point is in front of it).
        const Matx23d& A = A_[view];
        const Vec3d dir = normalize(Vec3d(A(0, 0), A(0, 1), A(0, 2)).cross(Vec3d(A(1, 0), A(1, 1), A(1, 2))));
        const Matx32d Apinv = A.t() * (A * A.t()).inv();
        const Vec3d c0 = Apinv * (p - Vec2d(b_[2 * view], b_[2 * view + 1]));
        ray.c = c0 - 1e4 * dir;
        ray.v = dir;
        if (dP)
        {
            *dP = Matx<double, 6, 2>::zeros();
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 2; ++c)
                    (*dP)(r, c) = Apinv(r, c);
        }
        if (dk)
            for (int r = 0; r < 6; ++r)
                for (int j = 0; j < 4; ++j)
                    dk[r * 4 + j] = (r < 3 && (j == 2 * view || j == 2 * view + 1)) ? -Apinv(r, j - 2 * view) : 0.0;
        return STATUS_OK;
    }

private:
    Matx23d A_[2];
    Vec4d b_;
};

Ptr<ImageFormationModel> affineRig()
{
    return makePtr<AffineRig>(Matx23d(100, 0, 10, 0, 100, 0), Matx23d(90, 5, -30, 3, 100, 2), Vec4d(320, 240, 300, 250));
}

using su_test::imagePointsOf;

double maxAbs(const Mat& a) { return cv::norm(a, NORM_INF); }

TEST(StereoUncertainty_Propagation, linearModelIsExactForLinearizationAndUnscented)
{
    // x^ = (A^T W A)^-1 A^T W (p - b): linear, so Sigma_x = (A^T Sigma_p^-1 A)^-1 exactly (eq. (8)), the
    // calibration part adds G Sigma_k G^T with G = dx^/db = -(A^T W A)^-1 A^T W, and the bias is G_p E[p - p-bar]
    // + G_b E[k - k-bar]. The UT integrates any linear map exactly, whatever alpha, beta, kappa.
    const Ptr<ImageFormationModel> model = affineRig();
    const Mat covP = (Mat_<double>(4, 4) << 0.5, 0.1, 0, 0, 0.1, 0.4, 0, 0, 0, 0, 1.0, -0.2, 0, 0, -0.2, 0.8);
    const Mat covK = Mat::diag((Mat_<double>(4, 1) << 0.3, 0.2, 0.1, 0.4));
    InputErrors errors;
    errors.imagePointCov = covP;
    errors.paramCov = covK;
    errors.imagePointBias = (Mat_<double>(4, 1) << 0.1, -0.2, 0.05, 0.3);
    errors.paramBias = (Mat_<double>(4, 1) << -0.1, 0.02, 0.0, 0.1);
    const Vec3d X(1, 2, 3);
    const Mat p = imagePointsOf(*model, X);

    Mat A(4, 3, CV_64F);
    for (int v = 0; v < 2; ++v)
    {
        Vec2d q;
        Matx23d J;
        model->projectPoint(v, X, q, &J);
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 3; ++c)
                A.at<double>(2 * v + r, c) = J(r, c);
    }
    const Mat N = A.t() * covP.inv() * A;
    const Mat G = N.inv() * A.t() * covP.inv();  // dx^/dp; dx^/db = -G
    const Mat expectedCov = N.inv() + G * covK * G.t();
    const Mat expectedBias = G * (Mat(errors.imagePointBias) - Mat(errors.paramBias));

    // Both costs: the affine views' rays have a constant direction, so the ray-distance cost is exactly linear
    // too, and its bias checks the signs of its dr/dp and dr/dk (a covariance alone is blind to them).
    // Sigma_x is ~1e-4 mm^2 here; 1e-12 relative is the rounding level of these 3x3 and 4x4 products for the
    // reprojection cost; the ray cost's origins lie 1e4 back along the rays, which costs four more digits.
    UnscentedPropagator::Params odd;
    odd.alpha = 0.5;
    odd.beta = 2;
    odd.kappa = -1;
    for (int cost : {COST_REPROJECTION, COST_RAY_DISTANCE})
    {
        Triangulator::Params tp;
        tp.cost = cost;
        const Ptr<Triangulator> tri = Triangulator::create(model, covP, tp);
        const double tol = (cost == COST_REPROJECTION ? 1e-12 : 1e-10) * maxAbs(expectedCov);
        for (const Ptr<ErrorPropagator>& prop : {Ptr<ErrorPropagator>(LinearizationPropagator::create()),
                                                 Ptr<ErrorPropagator>(UnscentedPropagator::create()),
                                                 Ptr<ErrorPropagator>(UnscentedPropagator::create(odd))})
        {
            const PointUncertainty u = prop->propagatePoint(tri, p, errors, Vec3d(X));
            ASSERT_EQ(STATUS_OK, u.status);
            EXPECT_LE(maxAbs(Mat(u.covariance) - expectedCov), tol) << prop->getDefaultName() << " cost " << cost;
            EXPECT_LE(maxAbs(Mat(u.bias) - expectedBias), 1e-9) << prop->getDefaultName() << " cost " << cost;
        }
    }
}

TEST(StereoUncertainty_UnscentedPropagator, sigmaPointsReproduceMeanAndCovariance)
{
    const Ptr<UnscentedPropagator> ut = UnscentedPropagator::create();
    const Mat mean = (Mat_<double>(3, 1) << 1, -2, 3);
    // A zero-variance component (a fixed parameter) must not make the square root fail.
    const Mat cov = (Mat_<double>(3, 3) << 2, 0.5, 0, 0.5, 1, 0, 0, 0, 0);
    Mat X, wm, wc;
    ut->sigmaPoints(mean, cov, X, wm, wc);
    ASSERT_EQ(7, X.rows);
    // The paper's setting: m = 3, lambda = alpha^2 (m + kappa) - m = 4: w_m0 = 4/7, w_i = 1/14.
    EXPECT_NEAR(4.0 / 7, wm.at<double>(0), 1e-15);
    EXPECT_NEAR(1.0 / 14, wm.at<double>(1), 1e-15);
    EXPECT_NEAR(1.0, sum(wm)[0], 1e-14);
    Mat m = Mat::zeros(1, 3, CV_64F), C = Mat::zeros(3, 3, CV_64F);
    for (int l = 0; l < X.rows; ++l)
        m += wm.at<double>(l) * X.row(l);
    for (int l = 0; l < X.rows; ++l)
        C += wc.at<double>(l) * (X.row(l) - m).t() * (X.row(l) - m);
    EXPECT_LE(maxAbs(m.t() - mean), 1e-14);
    EXPECT_LE(maxAbs(C - cov), 1e-14);
    for (int l = 0; l < X.rows; ++l)
        EXPECT_EQ(0.0, X.at<double>(l, 2) - 3.0);
}

// The propagators evaluate T itself: each UT sigma point (the public sigmaPoints() of Sigma_p) is
// Triangulator::triangulatePoint() without a guess, so the UT mean is the weighted sum of those solves bit for
// bit, far in the tails (sigma_p = 100 px: sigma points 200 px off) and with near-parallel rays (z = 30 m).
TEST(StereoUncertainty_UnscentedPropagator, sigmaPointsAreTheTriangulatorsSolves)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Ptr<UnscentedPropagator> ut = UnscentedPropagator::create();
    const struct { Vec3d X; double sigma; } cases[] = {
        {Vec3d(100, -50, 2000), 1.0}, {Vec3d(0, 0, 2000), 100.0}, {Vec3d(0, 0, 30000), 1.0}};
    for (const auto& c : cases)
    {
        const Mat p = imagePointsOf(*rig, c.X);
        InputErrors e;
        e.imagePointCov = Mat(1, 1, CV_64F, Scalar(c.sigma * c.sigma));
        const PointUncertainty u = ut->propagatePoint(tri, p, e);
        ASSERT_EQ(STATUS_OK, u.status) << c.X << " " << c.sigma;
        Mat X, wm, wc;
        ut->sigmaPoints(p.reshape(1, 4), Mat::eye(4, 4, CV_64F) * (c.sigma * c.sigma), X, wm, wc);
        Vec3d mean(0, 0, 0);
        for (int l = 0; l < X.rows; ++l)
        {
            Vec3d x;
            ASSERT_EQ(STATUS_OK, tri->triangulatePoint(X.ptr<double>(l), x)) << l;
            for (int a = 0; a < 3; ++a)
                mean[a] += wm.at<double>(l) * x[a];
        }
        for (int a = 0; a < 3; ++a)
            EXPECT_EQ(mean[a], u.mean[a]) << c.X << " " << c.sigma << " component " << a;
    }
}

TEST(StereoUncertainty_UnscentedPropagator, centreCovarianceWeightInClosedForm)
{
    // y = x^2, x ~ N(mu, s^2), m = 1: the sigma points are mu and mu +- sqrt(1 + lambda) s, and the UT variance is
    // 4 mu^2 s^2 + (alpha^2 kappa + beta) s^4 (expand the weighted sum; beta enters only through w_c0). With
    // alpha = 0.5, beta = 2, kappa = 2: 4 mu^2 s^2 + 2.5 s^4.
    UnscentedPropagator::Params p;
    p.alpha = 0.5;
    p.beta = 2;
    p.kappa = 2;
    const double mu = 1.5, sd = 0.7;
    Mat X, wm, wc;
    UnscentedPropagator::create(p)->sigmaPoints(Mat(1, 1, CV_64F, Scalar(mu)), Mat(1, 1, CV_64F, Scalar(sd * sd)), X, wm, wc);
    double mean = 0, var = 0;
    for (int l = 0; l < 3; ++l)
        mean += wm.at<double>(l) * X.at<double>(l) * X.at<double>(l);
    for (int l = 0; l < 3; ++l)
        var += wc.at<double>(l) * std::pow(X.at<double>(l) * X.at<double>(l) - mean, 2);
    EXPECT_NEAR(mu * mu + sd * sd, mean, 1e-14);  // the UT's mean of x^2 is exact
    EXPECT_NEAR(4 * mu * mu * sd * sd + 2.5 * std::pow(sd, 4), var, 1e-13);
}

TEST(StereoUncertainty_UnscentedPropagator, rejectsInvalidParameters)
{
    UnscentedPropagator::Params p;
    p.alpha = 0;
    try
    {
        UnscentedPropagator::create(p);
        ADD_FAILURE() << "alpha = 0 accepted";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string::npos, e.err.find("alpha")) << e.err;
    }
    p.alpha = 1;
    p.kappa = -5;  // m + lambda = m + kappa <= 0 for m <= 5
    const Ptr<UnscentedPropagator> ut = UnscentedPropagator::create(p);
    Mat X, wm, wc;
    try
    {
        ut->sigmaPoints(Mat::zeros(4, 1, CV_64F), Mat::eye(4, 4, CV_64F), X, wm, wc);
        ADD_FAILURE() << "m + lambda <= 0 accepted";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string::npos, e.err.find("m + lambda")) << e.err;
    }
}

TEST(StereoUncertainty_PointUncertainty, ellipsoidOfADiagonalCovariance)
{
    PointUncertainty u;
    u.covariance = Matx33d(4, 0, 0, 0, 9, 0, 0, 0, 1);
    const ConfidenceEllipsoid e = u.ellipsoid(0.9545);
    const double q = chiSquaredQuantile(0.9545, 3);  // 8.0249...
    EXPECT_NEAR(8.0249, q, 1e-4);
    EXPECT_NEAR(3 * std::sqrt(q), e.semiAxes[0], 1e-12);
    EXPECT_NEAR(2 * std::sqrt(q), e.semiAxes[1], 1e-12);
    EXPECT_NEAR(1 * std::sqrt(q), e.semiAxes[2], 1e-12);
    EXPECT_NEAR(1.0, std::abs(e.axes(1, 0)), 1e-12);  // the largest axis is along y
    EXPECT_THROW(u.ellipsoid(1.0), cv::Exception);
}

TEST(StereoUncertainty_Propagation, distributionHelpersMatchKnownValues)
{
    // Reference values: the standard normal 0.97725 quantile is 2.0000 (to 4 digits); chi2(1) at P = 0.9545
    // is z^2 with z = 2.0000 (to 1e-3); chi2(3) at 0.95 is 7.814727903 (tables).
    EXPECT_NEAR(2.0, normalQuantile(0.5 + 0.9545 / 2), 1e-3);
    EXPECT_NEAR(7.814727903251178, chiSquaredQuantile(0.95, 3), 1e-9);
    EXPECT_THROW(normalQuantile(1.0), cv::Exception);
    EXPECT_THROW(chiSquaredQuantile(0.5, 0), cv::Exception);
}

// ---- against Monte Carlo ------------------------------------------------------------------------------

/** Monte Carlo tolerance for a standard deviation: the method must agree with Monte Carlo within
`claim` (relative) plus 4 Monte Carlo standard errors of the MC sigma (the MC's own error, 4 sigma so that
a correct method fails with probability ~1e-4 per comparison). With 2e4 samples that allows ~3% in all;
the 1% claim itself is checked with 1e6 samples by the DISABLED_ test below (4 s.e. = 0.3%). */
void expectSigmaAgrees(double sigmaMethod, double sigmaMc, double stderrMc, double claim, const std::string& what)
{
    EXPECT_LE(std::abs(sigmaMethod - sigmaMc), claim * sigmaMc + 4 * stderrMc)
        << what << ": method " << sigmaMethod << " MC " << sigmaMc << " +- " << stderrMc;
}

struct Case
{
    Vec3d X;
    double sigmaP;
};

void checkMethodsAgainstMonteCarlo(const Ptr<ImageFormationModel>& model, const std::vector<Case>& cases, int samples,
                                   double claim)
{
    MonteCarloPropagator::Params mp;
    mp.numSamples = samples;
    const Ptr<ErrorPropagator> mc = MonteCarloPropagator::create(mp), lin = LinearizationPropagator::create(),
                               ut = UnscentedPropagator::create();
    for (const Case& c : cases)
    {
        InputErrors errors;
        errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(c.sigmaP * c.sigmaP));
        const Ptr<Triangulator> tri = Triangulator::create(model, errors.imagePointCov);
        const Mat p = imagePointsOf(*model, c.X);
        const PointUncertainty um = mc->propagatePoint(tri, p, errors, Vec3d(c.X));
        const PointUncertainty ul = lin->propagatePoint(tri, p, errors, Vec3d(c.X));
        const PointUncertainty uu = ut->propagatePoint(tri, p, errors, Vec3d(c.X));
        ASSERT_EQ(STATUS_OK, um.status);
        ASSERT_EQ(STATUS_OK, ul.status);
        ASSERT_EQ(STATUS_OK, uu.status);
        EXPECT_EQ(0, um.monteCarlo.numFailed);
        std::ostringstream where;
        where << "X = " << c.X << ", sigma_p = " << c.sigmaP;
        for (int a = 0; a < 3; ++a)
        {
            const double se = um.monteCarlo.stderrSigma.at<double>(a);
            expectSigmaAgrees(ul.sigma()[a], um.sigma()[a], se, claim, "linearization " + where.str() + " axis " + std::to_string(a));
            expectSigmaAgrees(uu.sigma()[a], um.sigma()[a], se, claim, "unscented " + where.str() + " axis " + std::to_string(a));
        }
        // The paper's finding: the bias is below 0.1% of z (Monte Carlo bias, within 4 of its standard errors).
        EXPECT_LE(std::abs(um.bias[2]), 1e-3 * c.X[2] + 4 * um.monteCarlo.stderrMean.at<double>(2)) << where.str();
        // Mahalanobis distances follow chi2(3): the KS statistic is below the 1% critical value.
        EXPECT_LT(um.monteCarlo.ksStatistic, um.monteCarlo.ksCriticalValue) << where.str();
    }
}

TEST(StereoUncertainty_Propagation, methodsAgreeWithMonteCarloOnPaperRig)
{
    // sigma_p = 1 px, centre and edge of the working volume. 2e4 samples: the MC sigma has a relative standard
    // error of 1/sqrt(2n) = 0.5%; the paper reports the methods within 1% of MC.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    checkMethodsAgainstMonteCarlo(rig, {{Vec3d(50, 0, 1000), 1.0}, {Vec3d(150, 80, 1000), 1.0},
                                        {Vec3d(0, 0, 2000), 1.0}, {Vec3d(-50, 0, 3000), 1.0}, {Vec3d(350, 250, 3000), 1.0}},
                                  20000, 0.01);
}

TEST(StereoUncertainty_Propagation, methodsAgreeWithMonteCarloOnPaperEndoscope)
{
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    checkMethodsAgainstMonteCarlo(endo, {{Vec3d(0, 0, 10), 0.3}, {Vec3d(2, 1, 10), 0.3}, {Vec3d(0, 0, 25), 0.3},
                                         {Vec3d(0, 0, 40), 0.3}, {Vec3d(8, 4, 30), 0.3}},
                                  20000, 0.01);
}

TEST(StereoUncertainty_Propagation, unscentedBiasAgreesWithMonteCarlo)
{
    // The second-order bias of the endoscope at z = 40 mm (sigma_p = 0.3 px) is about 0.01 mm: Monte Carlo with
    // 2e5 samples resolves it (s.e. ~0.0014 mm, so |bias| > 4 s.e.), the UT must agree within 4 s.e., and the
    // first-order linearization, which has no bias, would fail the first check.
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    InputErrors errors;
    errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(0.09));
    const Ptr<Triangulator> tri = Triangulator::create(endo, errors.imagePointCov);
    const Mat p = imagePointsOf(*endo, Vec3d(0, 0, 40));
    MonteCarloPropagator::Params mp;
    mp.numSamples = 200000;
    const PointUncertainty um = MonteCarloPropagator::create(mp)->propagatePoint(tri, p, errors, Vec3d(0, 0, 40));
    const PointUncertainty uu = UnscentedPropagator::create()->propagatePoint(tri, p, errors, Vec3d(0, 0, 40));
    const double se = um.monteCarlo.stderrMean.at<double>(2);
    EXPECT_GT(std::abs(um.bias[2]), 4 * se);
    EXPECT_LE(std::abs(uu.bias[2] - um.bias[2]), 4 * se) << "UT " << uu.bias[2] << " MC " << um.bias[2] << " +- " << se;
}

TEST(StereoUncertainty_Propagation, endoscopeFirstOrderSigmaZMatchesSpec)
{
    // prism-model.md: first-order sigma_z for sigma_p = 0.3 px at z = 10, 20, 25, 30, 40 mm (to +-2%).
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const double z[5] = {10, 20, 25, 30, 40}, expected[5] = {0.0370, 0.1539, 0.2420, 0.3499, 0.6250};
    InputErrors errors;
    errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(0.09));
    const Ptr<Triangulator> tri = Triangulator::create(endo, errors.imagePointCov);
    for (int i = 0; i < 5; ++i)
    {
        const PointUncertainty u =
            LinearizationPropagator::create()->propagatePoint(tri, imagePointsOf(*endo, Vec3d(0, 0, z[i])), errors);
        ASSERT_EQ(STATUS_OK, u.status);
        EXPECT_NEAR(expected[i], u.sigma()[2], 0.02 * expected[i]) << "z = " << z[i];
    }
}

TEST(StereoUncertainty_Propagation, calibrationErrorAgreesWithMonteCarloAndCorrelatesPoints)
{
    // Two points measured with the same (uncertain) calibration: all methods within 2% of MC on every sigma,
    // and the cross-covariance block is not zero (eq. (11): Sigma_xr is not block-diagonal) and agrees with MC.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    InputErrors errors;
    errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(1.0));
    errors.paramCov = su_test::rigCalibrationCov(*rig);
    const Ptr<Triangulator> tri = Triangulator::create(rig, errors.imagePointCov);
    const Vec3d X1(0, 0, 2000), X2(300, 100, 2500);
    Mat P;
    vconcat(imagePointsOf(*rig, X1), imagePointsOf(*rig, X2), P);
    MonteCarloPropagator::Params mp;
    mp.numSamples = 20000;
    const PointSetUncertainty um = MonteCarloPropagator::create(mp)->propagatePoints(tri, P, errors);
    ASSERT_EQ(STATUS_OK, um.status);
    EXPECT_EQ(0, um.monteCarlo.numFailed);
    for (const Ptr<ErrorPropagator>& prop : {Ptr<ErrorPropagator>(LinearizationPropagator::create()),
                                             Ptr<ErrorPropagator>(UnscentedPropagator::create())})
    {
        const PointSetUncertainty u = prop->propagatePoints(tri, P, errors);
        ASSERT_EQ(STATUS_OK, u.status);
        for (int a = 0; a < 6; ++a)
            expectSigmaAgrees(std::sqrt(u.covariance.at<double>(a, a)), std::sqrt(um.covariance.at<double>(a, a)),
                              um.monteCarlo.stderrSigma.at<double>(a), 0.02, prop->getDefaultName() + " component " + std::to_string(a));
        // z1-z2 correlation: with the calibration error it is clearly positive (both depths scale together).
        const double rho = u.covariance.at<double>(2, 5) / std::sqrt(u.covariance.at<double>(2, 2) * u.covariance.at<double>(5, 5));
        const double rhoMc = um.covariance.at<double>(2, 5) / std::sqrt(um.covariance.at<double>(2, 2) * um.covariance.at<double>(5, 5));
        // The standard error of a sample correlation is (1 - rho^2)/sqrt(n).
        EXPECT_NEAR(rhoMc, rho, 4 * (1 - rhoMc * rhoMc) / std::sqrt(20000.0) + 0.02) << prop->getDefaultName();
        EXPECT_GT(rho, 0.1) << prop->getDefaultName();
    }
    // Without calibration error the two points are independent.
    InputErrors noCalib;
    noCalib.imagePointCov = errors.imagePointCov;
    const PointSetUncertainty u0 = LinearizationPropagator::create()->propagatePoints(tri, P, noCalib);
    EXPECT_EQ(0.0, maxAbs(u0.covariance(Rect(3, 0, 3, 3))));
}

//! A diagonal Sigma_k: 1e-3 relative on every non-zero parameter, 1e-3 absolute on the zero ones.
Mat relativeParamCov(const ImageFormationModel& model)
{
    Mat k;
    model.getParams(k);
    Mat sd(k.rows, 1, CV_64F);
    for (int i = 0; i < k.rows; ++i)
        sd.at<double>(i) = 1e-3 * std::max(1.0, std::abs(k.at<double>(i)));
    return Mat::diag(sd.mul(sd));
}

// With calibration error each sigma point's model is the propagator's copy updated in place (only the parts of
// a view, or of the prism's channels, whose parameters changed; the prism's pose alone without retracing its
// planes): the UT mean must be the weighted sum of T with withParams() models at the public sigmaPoints() of
// (p, k) bit for bit. Sigma_k: all parameters, and the prism's lensFromWorld pose alone (its fast path).
TEST(StereoUncertainty_UnscentedPropagator, sigmaPointModelsUpdatedInPlaceAreWithParamsModels)
{
    for (const char* name : {"paper-rig", "paper-endoscope", "paper-endoscope-pose"})
    {
        const bool rig = std::string(name) == "paper-rig", poseOnly = std::string(name) == "paper-endoscope-pose";
        const Ptr<ImageFormationModel> model = builtinModel(rig ? "paper-rig" : "paper-endoscope");
        const double sp = rig ? 1.0 : 0.3;
        const Ptr<Triangulator> tri = Triangulator::create(model, Mat(1, 1, CV_64F, Scalar(sp * sp)));
        const Mat p = imagePointsOf(*model, rig ? Vec3d(100, -50, 2000) : Vec3d(-1, 0.5, 25));
        InputErrors e;
        e.imagePointCov = Mat(1, 1, CV_64F, Scalar(sp * sp));
        e.paramCov = relativeParamCov(*model);
        if (poseOnly)
            for (int i = 0; i < 20; ++i)  // PrismModel's parameters 20..25: lensFromWorld rx ry rz tx ty tz
                e.paramCov.at<double>(i, i) = 0;
        const Ptr<UnscentedPropagator> ut = UnscentedPropagator::create();
        // One thread: the sigma points in sequence on one model copy (each thread's copy sees a run of them).
        setNumThreads(1);
        const PointUncertainty u = ut->propagatePoint(tri, p, e);
        setNumThreads(-1);
        ASSERT_EQ(STATUS_OK, u.status) << name;
        const PointUncertainty uThreads = ut->propagatePoint(tri, p, e);
        Mat k0;
        model->getParams(k0);
        std::vector<int> active;
        for (int i = 0; i < k0.rows; ++i)
            if (e.paramCov.at<double>(i, i) > 0)
                active.push_back(i);
        const int mk = (int)active.size();
        Mat mean(4 + mk, 1, CV_64F), cov = Mat::zeros(4 + mk, 4 + mk, CV_64F);
        for (int a = 0; a < 4; ++a)
        {
            mean.at<double>(a) = p.at<double>(a);
            cov.at<double>(a, a) = sp * sp;
        }
        for (int a = 0; a < mk; ++a)
        {
            mean.at<double>(4 + a) = k0.at<double>(active[a]);
            cov.at<double>(4 + a, 4 + a) = e.paramCov.at<double>(active[a], active[a]);
        }
        Mat X, wm, wc;
        ut->sigmaPoints(mean, cov, X, wm, wc);
        Vec3d expected(0, 0, 0);
        for (int l = 0; l < X.rows; ++l)
        {
            Mat k = k0.clone();
            for (int a = 0; a < mk; ++a)
                k.at<double>(active[a]) = X.at<double>(l, 4 + a);
            const Ptr<Triangulator> t = Triangulator::create(model->withParams(k), e.imagePointCov);
            Vec3d x;
            ASSERT_EQ(STATUS_OK, t->triangulatePoint(X.ptr<double>(l), x)) << name << " " << l;
            for (int a = 0; a < 3; ++a)
                expected[a] += wm.at<double>(l) * x[a];
        }
        for (int a = 0; a < 3; ++a)
        {
            EXPECT_EQ(expected[a], u.mean[a]) << name << " component " << a;
            EXPECT_EQ(expected[a], uThreads.mean[a]) << name << " component " << a << ", default threads";
        }
    }
}

/** dx^/dp and dx^/dk by central differences of the triangulator itself (T as a black box, re-solved for
each perturbed input from the nominal estimate), and the covariance they give. */
Mat finiteDifferenceCovariance(const Ptr<Triangulator>& tri, const Mat& p, const InputErrors& errors)
{
    const Ptr<ImageFormationModel> model = tri->getModel();
    const int n2 = (int)p.total(), np = model->numParams();
    Vec3d x0;
    CV_Assert(tri->triangulatePoint(p.ptr<double>(), x0) == STATUS_OK);
    // Steps: 1e-3 px and 1e-6 relative on k. T is solved to ~1e-12 relative, so the rounding part of the
    // difference quotient is ~1e-12 |x| / h (3e-6 mm/px at 3000 mm, against derivatives of ~1-10 mm/px), and the
    // truncation part, O(h^2) times the third derivative of T, is smaller still.
    const double hp = 1e-3;
    Mat A(3, n2, CV_64F);
    for (int c = 0; c < n2; ++c)
    {
        Mat pp = p.clone(), pm = p.clone();
        pp.at<double>(c) += hp;
        pm.at<double>(c) -= hp;
        Vec3d xp, xm;
        CV_Assert(tri->triangulatePoint(pp.ptr<double>(), xp, &x0) == STATUS_OK);
        CV_Assert(tri->triangulatePoint(pm.ptr<double>(), xm, &x0) == STATUS_OK);
        for (int a = 0; a < 3; ++a)
            A.at<double>(a, c) = (xp[a] - xm[a]) / (2 * hp);
    }
    const Mat covP = errors.imagePointCov.total() == 1 ? Mat::eye(n2, n2, CV_64F) * errors.imagePointCov.at<double>(0)
                                                        : errors.imagePointCov;
    Mat cov = A * covP * A.t();
    if (!errors.paramCov.empty())
    {
        Mat k0;
        model->getParams(k0);
        Mat B = Mat::zeros(3, np, CV_64F);
        for (int j = 0; j < np; ++j)
        {
            if (errors.paramCov.at<double>(j, j) == 0)
                continue;
            const double hk = 1e-6 * std::max(1.0, std::abs(k0.at<double>(j)));
            Mat kp = k0.clone(), km = k0.clone();
            kp.at<double>(j) += hk;
            km.at<double>(j) -= hk;
            Vec3d xp, xm;
            const Ptr<Triangulator> tp = Triangulator::create(model->withParams(kp), tri->getImagePointCov(), tri->getParams());
            const Ptr<Triangulator> tm = Triangulator::create(model->withParams(km), tri->getImagePointCov(), tri->getParams());
            CV_Assert(tp->triangulatePoint(p.ptr<double>(), xp, &x0) == STATUS_OK);
            CV_Assert(tm->triangulatePoint(p.ptr<double>(), xm, &x0) == STATUS_OK);
            for (int a = 0; a < 3; ++a)
                B.at<double>(a, j) = (xp[a] - xm[a]) / (2 * hk);
        }
        cov += B * errors.paramCov * B.t();
    }
    return cov;
}

TEST(StereoUncertainty_LinearizationPropagator, matchesFiniteDifferencesOfTheTriangulator)
{
    // The analytic dr/dx, dr/dp, dr/dk of both costs on both models, with calibration error, checked through the
    // covariance they give against the triangulator differentiated numerically: agreement to 1e-5 relative of
    // the largest entry (the finite-difference error bound above, with margin).
    struct Sys { const char* name; Vec3d X; double sigma; };
    for (const Sys& sys : {Sys{"paper-rig", Vec3d(150, -80, 2200), 1.0}, Sys{"paper-endoscope", Vec3d(-2, 1.5, 22), 0.3}})
    {
        const Ptr<ImageFormationModel> model = builtinModel(sys.name);
        InputErrors errors;
        errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(sys.sigma * sys.sigma));
        errors.paramCov = relativeParamCov(*model);
        for (int cost : {COST_REPROJECTION, COST_RAY_DISTANCE})
        {
            Triangulator::Params tp;
            tp.cost = cost;
            const Ptr<Triangulator> tri = Triangulator::create(model, errors.imagePointCov, tp);
            const Mat p = imagePointsOf(*model, sys.X);
            const PointUncertainty u = LinearizationPropagator::create()->propagatePoint(tri, p, errors);
            ASSERT_EQ(STATUS_OK, u.status);
            const Mat expected = finiteDifferenceCovariance(tri, p, errors);
            EXPECT_LE(maxAbs(Mat(u.covariance) - expected), 1e-5 * maxAbs(expected)) << sys.name << " cost " << cost;
        }
    }
}

TEST(StereoUncertainty_LinearizationPropagator, nonZeroResidualUsesTheFullHessian)
{
    // Measured image points that are not consistent (3 px off the epipolar line): the residual at x^ is not
    // zero, the Gauss-Newton form is no longer exact and the propagator differentiates the gradient. Its
    // covariance must equal the triangulator differentiated numerically (the exact first-order answer for
    // these measured points).
    for (const char* name : {"paper-rig", "paper-endoscope"})
    {
        const Ptr<ImageFormationModel> model = builtinModel(name);
        const bool rig = std::string(name) == "paper-rig";
        InputErrors errors;
        errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(rig ? 1.0 : 0.09));
        for (int cost : {COST_REPROJECTION, COST_RAY_DISTANCE})
        {
            Triangulator::Params tp;
            tp.cost = cost;
            const Ptr<Triangulator> tri = Triangulator::create(model, errors.imagePointCov, tp);
            Mat p = imagePointsOf(*model, rig ? Vec3d(0, 0, 2000) : Vec3d(0, 0, 25));
            p.at<double>(1) += 3.0;  // v1: off the epipolar line
            p.at<double>(3) -= 3.0;
            const PointUncertainty u = LinearizationPropagator::create()->propagatePoint(tri, p, errors);
            ASSERT_EQ(STATUS_OK, u.status);
            const Mat expected = finiteDifferenceCovariance(tri, p, errors);
            EXPECT_LE(maxAbs(Mat(u.covariance) - expected), 1e-5 * maxAbs(expected)) << name << " cost " << cost;
        }
    }
}

TEST(StereoUncertainty_LinearizationPropagator, nonZeroResidualWithCalibrationErrorMatchesFiniteDifferences)
{
    // The non-zero-residual path with calibration error: dPhi/dp in closed form for the reprojection cost (Phi
    // is linear in p there), dPhi/dk by central differences on the model updated in place, for the reprojection
    // cost without back-projecting again. Checked against the triangulator differentiated numerically, to the
    // same 1e-5 relative as the zero-residual case above.
    for (const char* name : {"paper-rig", "paper-endoscope"})
    {
        const Ptr<ImageFormationModel> model = builtinModel(name);
        const bool rig = std::string(name) == "paper-rig";
        InputErrors errors;
        errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(rig ? 1.0 : 0.09));
        errors.paramCov = relativeParamCov(*model);
        for (int cost : {COST_REPROJECTION, COST_RAY_DISTANCE})
        {
            Triangulator::Params tp;
            tp.cost = cost;
            const Ptr<Triangulator> tri = Triangulator::create(model, errors.imagePointCov, tp);
            Mat p = imagePointsOf(*model, rig ? Vec3d(150, -80, 2200) : Vec3d(-2, 1.5, 22));
            p.at<double>(1) += rig ? 3.0 : 1.0;  // v1: off the epipolar line
            p.at<double>(3) -= rig ? 3.0 : 1.0;
            const PointUncertainty u = LinearizationPropagator::create()->propagatePoint(tri, p, errors);
            ASSERT_EQ(STATUS_OK, u.status) << name << " cost " << cost;
            const Mat expected = finiteDifferenceCovariance(tri, p, errors);
            EXPECT_LE(maxAbs(Mat(u.covariance) - expected), 1e-5 * maxAbs(expected)) << name << " cost " << cost;
        }
    }
}

/** Quantile q of sorted values, Hyndman-Fan type 7 (what MonteCarloStatistics documents), from a full sort. */
double sortedQuantile(const std::vector<double>& v, double q)
{
    q = std::min(1.0, std::max(0.0, q));
    const double h = (v.size() - 1) * q;
    const size_t lo = (size_t)std::floor(h), hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - lo) * (v[hi] - v[lo]);
}

// The Monte Carlo statistics select their order statistics instead of sorting each column, and evaluate the
// chi2 distribution function in closed form for d <= 8: the same bounds and standard errors bit for bit as a
// full sort, and the Kolmogorov-Smirnov distance of Boost's chi2(d), for one point (d = 3) and two (d = 6).
TEST(StereoUncertainty_MonteCarloPropagator, statisticsEqualThoseOfTheSortedSamples)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig, Mat(1, 1, CV_64F, Scalar(1.0)));
    MonteCarloPropagator::Params mp;
    mp.numSamples = 20000;
    mp.keepSamples = true;
    const Ptr<MonteCarloPropagator> mc = MonteCarloPropagator::create(mp);
    InputErrors e;
    e.imagePointCov = Mat(1, 1, CV_64F, Scalar(100.0));  // 10 px: skewed, long-tailed depth
    Mat p;
    vconcat(imagePointsOf(*rig, Vec3d(100, -50, 2500)), imagePointsOf(*rig, Vec3d(-200, 80, 1500)), p);
    for (int M : {1, 2})
    {
        const PointSetUncertainty u = mc->propagatePoints(tri, p.rowRange(0, M), e);
        ASSERT_EQ(STATUS_OK, u.status);
        const MonteCarloStatistics& s = u.monteCarlo;
        const Mat& Y = s.samples;
        ASSERT_EQ(3 * M, Y.cols);
        const double P = s.probability, qlo = 0.5 * (1 - P), qhi = 0.5 * (1 + P);
        for (int c = 0; c < Y.cols; ++c)
        {
            std::vector<double> v(Y.rows);
            for (int i = 0; i < Y.rows; ++i)
                v[i] = Y.at<double>(i, c);
            std::sort(v.begin(), v.end());
            const auto stderrAt = [&](double q) {
                const double h = std::sqrt(q * (1 - q) / v.size());
                return 0.5 * (sortedQuantile(v, q + h) - sortedQuantile(v, q - h));
            };
            EXPECT_EQ(sortedQuantile(v, qlo), s.lower.at<double>(c)) << M << " " << c;
            EXPECT_EQ(sortedQuantile(v, qhi), s.upper.at<double>(c)) << M << " " << c;
            EXPECT_EQ(stderrAt(qlo), s.stderrLower.at<double>(c)) << M << " " << c;
            EXPECT_EQ(stderrAt(qhi), s.stderrUpper.at<double>(c)) << M << " " << c;
        }
        std::vector<double> d2(s.mahalanobis.begin<double>(), s.mahalanobis.end<double>());
        ASSERT_EQ((size_t)Y.rows, d2.size());
        std::sort(d2.begin(), d2.end());
        const boost::math::chi_squared_distribution<double> chi2(3.0 * M);
        double D = 0;
        const double n = (double)d2.size();
        for (size_t k = 0; k < d2.size(); ++k)
        {
            const double F = boost::math::cdf(chi2, std::max(0.0, d2[k]));
            D = std::max(D, std::max((k + 1) / n - F, F - k / n));
        }
        EXPECT_NEAR(D, s.ksStatistic, 1e-13) << M;
        EXPECT_GT(s.ksStatistic, 1e-3) << M;  // a real distance (the depth is skewed at 10 px), not 0
    }
}

TEST(StereoUncertainty_MonteCarloPropagator, independentOfThreadCountAndReproducible)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    InputErrors errors;
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat p = imagePointsOf(*rig, Vec3d(0, 0, 2000));
    MonteCarloPropagator::Params mp;
    mp.numSamples = 5000;
    const Ptr<ErrorPropagator> mc = MonteCarloPropagator::create(mp);
    const int threads = getNumThreads();
    setNumThreads(1);
    const PointUncertainty a = mc->propagatePoint(tri, p, errors);
    setNumThreads(std::max(2, threads));
    const PointUncertainty b = mc->propagatePoint(tri, p, errors);
    setNumThreads(threads);
    EXPECT_EQ(0.0, cv::norm(a.mean - b.mean));
    EXPECT_EQ(0.0, cv::norm(Mat(a.covariance), Mat(b.covariance), NORM_INF));
    mp.seed = 99;
    const PointUncertainty c = MonteCarloPropagator::create(mp)->propagatePoint(tri, p, errors);
    EXPECT_NE(0.0, cv::norm(a.mean - c.mean));
    // Another seed: the two runs' means and sigmas agree within 3 of their combined standard errors (the issue's
    // criterion; each comparison fails by chance with probability 0.27%, and the seeds are fixed).
    for (int ax = 0; ax < 3; ++ax)
    {
        const double se = std::hypot(a.monteCarlo.stderrMean.at<double>(ax), c.monteCarlo.stderrMean.at<double>(ax));
        EXPECT_LE(std::abs(a.mean[ax] - c.mean[ax]), 3 * se);
        const double ses = std::hypot(a.monteCarlo.stderrSigma.at<double>(ax), c.monteCarlo.stderrSigma.at<double>(ax));
        EXPECT_LE(std::abs(a.sigma()[ax] - c.sigma()[ax]), 3 * ses);
    }
}

TEST(StereoUncertainty_MonteCarloPropagator, batchRowsDrawIndependentlyOfThreadCount)
{
    // Three identical rows: each its own stream seeded from (seed, row), so the rows' means differ (by Monte
    // Carlo error), row 0 is propagatePoint()'s result, and the whole batch is the same on 1 and 2 threads.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat p = imagePointsOf(*rig, Vec3d(0, 0, 2000));
    Mat rows;
    for (int i = 0; i < 3; ++i)
        rows.push_back(p.reshape(1, 1));
    MonteCarloPropagator::Params mp;
    mp.numSamples = 2000;
    const Ptr<ErrorPropagator> mc = MonteCarloPropagator::create(mp);
    const InputErrors errors;
    const int threads = getNumThreads();
    setNumThreads(1);
    Mat means1, covs1, st1;
    mc->propagateBatch(tri, rows, errors, means1, covs1, noArray(), st1);
    setNumThreads(std::max(2, threads));
    Mat means2, covs2;
    mc->propagateBatch(tri, rows, errors, means2, covs2);
    setNumThreads(threads);
    ASSERT_EQ(0, countNonZero(st1 != STATUS_OK));
    EXPECT_EQ(0.0, cv::norm(means1, means2, NORM_INF));
    EXPECT_EQ(0.0, cv::norm(covs1, covs2, NORM_INF));
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b)
            EXPECT_NE(0.0, cv::norm(means1.row(a), means1.row(b), NORM_INF)) << "rows " << a << " and " << b;
    const PointUncertainty single = mc->propagatePoint(tri, p, errors);
    EXPECT_EQ(0.0, cv::norm(Mat(single.mean).reshape(1, 1), means1.row(0), NORM_INF));
}

TEST(StereoUncertainty_MonteCarloPropagator, adaptiveModeReachesTheTolerance)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat p = imagePointsOf(*rig, Vec3d(0, 0, 1000));
    MonteCarloPropagator::Params mp;
    mp.tolerance = 0.05;   // mm; sigma_z ~ 1.7 mm, so the percentile bounds need a few 10^4 samples
    mp.batchSize = 2000;
    mp.maxSamples = 400000;
    const PointUncertainty u = MonteCarloPropagator::create(mp)->propagatePoint(tri, p, InputErrors());
    ASSERT_EQ(STATUS_OK, u.status);
    EXPECT_LT(u.monteCarlo.numSamples, mp.maxSamples);
    EXPECT_EQ(0, u.monteCarlo.numSamples % mp.batchSize);
    // At the stop, the standard errors of what it reports are at most about delta / 2 (2 s.e. <= delta).
    // The percentile bounds are the slowest figures (they decide the stop): check them too.
    for (int a = 0; a < 3; ++a)
    {
        EXPECT_LE(2 * u.monteCarlo.stderrMean.at<double>(a), mp.tolerance * 1.5);
        EXPECT_LE(2 * u.monteCarlo.stderrSigma.at<double>(a), mp.tolerance * 1.5);
        EXPECT_LE(2 * u.monteCarlo.stderrLower.at<double>(a), mp.tolerance * 1.5);
        EXPECT_LE(2 * u.monteCarlo.stderrUpper.at<double>(a), mp.tolerance * 1.5);
    }
}

/** The point (and with depthSquared its depth squared / 1000 as a 4th value: the statistics' general-d path),
undefined on about a third of the samples (a deterministic function of the sample's bits), so that the
statistics must drop failed rows from the middle of every batch. */
class PointFailingOnAThird CV_FINAL : public PointFunction
{
public:
    explicit PointFailingOnAThird(bool depthSquared = false) : depthSquared_(depthSquared) {}
    int dims() const CV_OVERRIDE { return depthSquared_ ? 4 : 3; }
    int value(const double* y, double* g) const CV_OVERRIDE
    {
        if ((int64)std::floor(y[0] * 1e6) % 3 == 0)
            return MEASUREMENT_DEGENERATE;
        std::copy(y, y + 3, g);
        if (depthSquared_)
            g[3] = y[2] * y[2] / 1000;
        return STATUS_OK;
    }
    int jacobian(const double*, double*) const CV_OVERRIDE { return MEASUREMENT_DEGENERATE; }

private:
    bool depthSquared_;
};

//! Bit-for-bit equality of two Monte Carlo results (every figure, the kept samples and distances).
void expectSameMonteCarloResult(const FunctionUncertainty& a, const FunctionUncertainty& b)
{
    ASSERT_EQ(a.status, b.status);
    EXPECT_EQ(a.monteCarlo.numSamples, b.monteCarlo.numSamples);
    EXPECT_EQ(a.monteCarlo.numFailed, b.monteCarlo.numFailed);
    const std::vector<std::pair<Mat, Mat>> figures = {
        {a.mean, b.mean}, {a.covariance, b.covariance}, {a.monteCarlo.stderrMean, b.monteCarlo.stderrMean},
        {a.monteCarlo.stderrSigma, b.monteCarlo.stderrSigma}, {a.monteCarlo.lower, b.monteCarlo.lower},
        {a.monteCarlo.upper, b.monteCarlo.upper}, {a.monteCarlo.stderrLower, b.monteCarlo.stderrLower},
        {a.monteCarlo.stderrUpper, b.monteCarlo.stderrUpper}, {a.monteCarlo.samples, b.monteCarlo.samples},
        {a.monteCarlo.mahalanobis, b.monteCarlo.mahalanobis}};
    for (size_t i = 0; i < figures.size(); ++i)
    {
        ASSERT_EQ(figures[i].first.size(), figures[i].second.size()) << "figure " << i;
        EXPECT_EQ(0.0, cv::norm(figures[i].first, figures[i].second, NORM_INF)) << "figure " << i;
    }
    EXPECT_EQ(a.monteCarlo.ksStatistic, b.monteCarlo.ksStatistic);
}

TEST(StereoUncertainty_MonteCarloPropagator, adaptiveModeEqualsFixedModeOfTheSameSamples)
{
    // Sample s depends on (seed, s) only, so the adaptive mode's N samples (kept batch by batch, failed rows
    // dropped in place) are the fixed mode's first N (one block): every figure must be the same to the bit, with
    // failed samples in every batch, on 1 and on 2 threads.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat p = imagePointsOf(*rig, Vec3d(30, -20, 1000));
    MonteCarloPropagator::Params mp;
    mp.tolerance = 0.1;  // mm: several batches of 1500 (sigma_z ~ 1.7 mm)
    mp.batchSize = 1500;
    mp.maxSamples = 300000;
    PropagationOptions options;
    options.keepSamples = true;
    const PointFailingOnAThird g;
    const int threads = getNumThreads();
    for (int t : {1, std::max(2, threads)})
    {
        setNumThreads(t);
        const FunctionUncertainty adaptive =
            MonteCarloPropagator::create(mp)->propagateFunction(tri, p, InputErrors(), g, options);
        ASSERT_EQ(STATUS_OK, adaptive.status);
        EXPECT_GE(adaptive.monteCarlo.numSamples, 3 * mp.batchSize);
        EXPECT_LT(adaptive.monteCarlo.numSamples, mp.maxSamples);
        EXPECT_GT(adaptive.monteCarlo.numFailed, adaptive.monteCarlo.numSamples / 5);
        EXPECT_EQ(adaptive.monteCarlo.numSamples - adaptive.monteCarlo.numFailed, adaptive.monteCarlo.samples.rows);
        MonteCarloPropagator::Params fixed = mp;
        fixed.tolerance = 0;
        fixed.numSamples = adaptive.monteCarlo.numSamples;
        const FunctionUncertainty once =
            MonteCarloPropagator::create(fixed)->propagateFunction(tri, p, InputErrors(), g, options);
        SCOPED_TRACE(cv::format("%d threads", t));
        expectSameMonteCarloResult(adaptive, once);
        // Without keepSamples (the samples are not moved into one matrix): the same figures.
        const FunctionUncertainty lean =
            MonteCarloPropagator::create(mp)->propagateFunction(tri, p, InputErrors(), g, PropagationOptions());
        EXPECT_TRUE(lean.monteCarlo.samples.empty());
        EXPECT_EQ(0.0, cv::norm(lean.covariance, once.covariance, NORM_INF));
        EXPECT_EQ(0.0, cv::norm(lean.monteCarlo.upper, once.monteCarlo.upper, NORM_INF));
        EXPECT_EQ(lean.monteCarlo.ksStatistic, once.monteCarlo.ksStatistic);
    }
    setNumThreads(threads);
}

TEST(StereoUncertainty_MonteCarloPropagator, statisticsIndependentOfThreadCount)
{
    // The statistics run in parallel over fixed chunks of the samples (partial sums added in chunk order, the
    // Kolmogorov-Smirnov sort split into parts of [0, 1]): every figure, the kept samples and distances must be
    // the same to the bit on 1, 2 and 4 threads, for d = 3 (the unrolled path) and d = 4, with failed samples
    // dropped from the middle of the chunks and a last chunk that is not full.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat p = imagePointsOf(*rig, Vec3d(30, -20, 1000));
    MonteCarloPropagator::Params mp;
    mp.numSamples = 20000;
    PropagationOptions options;
    options.keepSamples = true;
    const PointFailingOnAThird g3, g4(true);
    const int threads = getNumThreads();
    for (const PointFunction* g : {(const PointFunction*)&g3, (const PointFunction*)&g4})
    {
        SCOPED_TRACE(cv::format("d = %d", g->dims()));
        const Ptr<MonteCarloPropagator> mc = MonteCarloPropagator::create(mp);
        setNumThreads(1);
        const FunctionUncertainty one = mc->propagateFunction(tri, p, InputErrors(), *g, options);
        const FunctionUncertainty lean = mc->propagateFunction(tri, p, InputErrors(), *g, PropagationOptions());
        ASSERT_EQ(STATUS_OK, one.status);
        EXPECT_GT(one.monteCarlo.numFailed, one.monteCarlo.numSamples / 5);
        EXPECT_NE(0, (one.monteCarlo.numSamples - one.monteCarlo.numFailed) % 1024);
        EXPECT_GT(one.monteCarlo.ksStatistic, 0.0);
        for (int t : {2, 4})
        {
            setNumThreads(t);
            SCOPED_TRACE(cv::format("%d threads", t));
            expectSameMonteCarloResult(one, mc->propagateFunction(tri, p, InputErrors(), *g, options));
            const FunctionUncertainty leanT = mc->propagateFunction(tri, p, InputErrors(), *g, PropagationOptions());
            EXPECT_EQ(0.0, cv::norm(lean.covariance, leanT.covariance, NORM_INF));
            EXPECT_EQ(0.0, cv::norm(lean.monteCarlo.lower, leanT.monteCarlo.lower, NORM_INF));
            EXPECT_EQ(lean.monteCarlo.ksStatistic, leanT.monteCarlo.ksStatistic);
        }
        setNumThreads(threads);
    }
}

TEST(StereoUncertainty_Propagation, badInputNamesTheArgument)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat p = imagePointsOf(*rig, Vec3d(0, 0, 2000));
    const Ptr<ErrorPropagator> lin = LinearizationPropagator::create();
    auto expectThrowMentioning = [&](const InputErrors& e, const std::string& what) {
        try
        {
            lin->propagatePoint(tri, p, e);
            ADD_FAILURE() << "no exception; expected one mentioning " << what;
        }
        catch (const cv::Exception& ex)
        {
            EXPECT_NE(std::string::npos, ex.err.find(what)) << ex.err;
        }
    };
    InputErrors e;
    e.imagePointCov = Mat::eye(3, 3, CV_64F);
    expectThrowMentioning(e, "errors.imagePointCov");
    e.imagePointCov = -Mat::eye(4, 4, CV_64F);
    expectThrowMentioning(e, "errors.imagePointCov");
    e.imagePointCov = Mat();
    e.paramCov = Mat::eye(5, 5, CV_64F);
    expectThrowMentioning(e, "errors.paramCov");
    e.paramCov = Mat::eye(rig->numParams(), rig->numParams(), CV_64F);
    e.paramCov.at<double>(0, 0) = std::numeric_limits<double>::quiet_NaN();
    expectThrowMentioning(e, "finite");
    e.paramCov = -Mat::eye(rig->numParams(), rig->numParams(), CV_64F);
    expectThrowMentioning(e, "semi-definite");
    MonteCarloPropagator::Params mp;
    mp.numSamples = 0;
    EXPECT_THROW(MonteCarloPropagator::create(mp), cv::Exception);
    mp.numSamples = 10;
    mp.probability = 1.5;
    EXPECT_THROW(MonteCarloPropagator::create(mp), cv::Exception);
    // A point behind the cameras: a status, not an exception.
    Mat behind = (Mat_<double>(1, 4) << 220, 240, 420, 240);
    const Mat K = (Mat_<double>(3, 3) << 1000, 0, 320, 0, 1000, 240, 0, 0, 1);
    const Ptr<PinholeRigModel> par = PinholeRigModel::create(K, noArray(), K, noArray(), Size(640, 480),
                                                             Mat::eye(3, 3, CV_64F), Mat((Mat_<double>(3, 1) << -200, 0, 0)));
    EXPECT_EQ(STATUS_BEHIND_VIEW, lin->propagatePoint(Triangulator::create(par), behind, InputErrors()).status);
}

// A batch promises a status per point: a row with NaN or Inf gets invalid_input and NaN results, the other
// rows the results they get alone (before the fix, the one bad row threw for the whole batch, every method).
TEST(StereoUncertainty_Propagation, batchRowWithNanOrInfGetsItsOwnStatus)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    Mat P;
    P.push_back(imagePointsOf(*rig, Vec3d(0, 0, 2000)));
    P.push_back(imagePointsOf(*rig, Vec3d(10, 0, 1500)));
    P.push_back(imagePointsOf(*rig, Vec3d(-40, 20, 2500)));
    P.at<double>(1, 2) = std::numeric_limits<double>::quiet_NaN();
    Mat PInf = P.clone();
    PInf.at<double>(1, 2) = std::numeric_limits<double>::infinity();
    InputErrors errors;
    errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(0.25));
    MonteCarloPropagator::Params mp;
    mp.numSamples = 200;
    const Ptr<ErrorPropagator> methods[3] = {LinearizationPropagator::create(), UnscentedPropagator::create(),
                                             MonteCarloPropagator::create(mp)};
    for (const Ptr<ErrorPropagator>& m : methods)
        for (const Mat& in : {P, PInf})
        {
            Mat means, covs, biases, status;
            ASSERT_NO_THROW(m->propagateBatch(tri, in, errors, means, covs, biases, status)) << m->getDefaultName();
            ASSERT_EQ(3, status.rows);
            EXPECT_EQ(STATUS_INVALID_INPUT, status.at<int>(1)) << m->getDefaultName();
            for (int c = 0; c < 3; ++c)
                EXPECT_TRUE(cvIsNaN(means.at<double>(1, c)));
            for (int row : {0, 2})
            {
                ASSERT_EQ(STATUS_OK, status.at<int>(row)) << m->getDefaultName() << " row " << row;
                EXPECT_TRUE(checkRange(means.row(row)) && checkRange(covs.row(row)));
                if (m.dynamicCast<MonteCarloPropagator>())
                    continue;  // a batch row's draws depend on its index, not those of a single point
                const PointUncertainty alone = m->propagatePoint(tri, in.row(row), errors);
                EXPECT_LE(maxAbs(means.row(row) - Mat(alone.mean).t()), 1e-9) << m->getDefaultName();
                EXPECT_LE(maxAbs(covs.row(row) - Mat(alone.covariance).reshape(1, 1)),
                          1e-9 * maxAbs(Mat(alone.covariance))) << m->getDefaultName();
            }
        }
}

// Sigma_k mixes px^2 (focal lengths ~1, principal points 0.25) and rad^2 (rotations 1e-8). The PSD check was
// relative to max|Sigma_k|, so a negative rotation variance of -1e-9 (a tenth of a realistic one) and a
// correlation of 1.05 between fx and rx passed; linearization then used the negative variance while the
// unscented transform and Monte Carlo dropped it (their square root clamps it), and the methods silently
// disagreed. Every method must reject both, naming the argument.
TEST(StereoUncertainty_Propagation, psdCheckOfMixedScaleCovarianceIsScaleInvariant)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat p = imagePointsOf(*rig, Vec3d(0, 0, 2000));
    const std::vector<String> names = rig->paramNames();
    const int fx = (int)(std::find(names.begin(), names.end(), "view1.fx") - names.begin());
    const int rx = (int)(std::find(names.begin(), names.end(), "view1.rx") - names.begin());
    ASSERT_LT(rx, (int)names.size());
    // sigma(fx) = 10 px (0.24% of fx, a mediocre calibration) beside rotation variances of 1e-8 rad^2: the
    // check relative to max|Sigma| (before #10) let both bad matrices below pass, 1e-12 * 100 px^2 * n > 1e-9.
    Mat good = su_test::rigCalibrationCov(*rig);
    good.at<double>(fx, fx) = 100;
    Mat negative = good.clone(), overCorrelated = good.clone();
    negative.at<double>(rx, rx) = -1e-9;
    overCorrelated.at<double>(fx, rx) = overCorrelated.at<double>(rx, fx) =
        1.05 * std::sqrt(good.at<double>(fx, fx) * good.at<double>(rx, rx));
    MonteCarloPropagator::Params mp;
    mp.numSamples = 50;
    const Ptr<ErrorPropagator> methods[3] = {LinearizationPropagator::create(), UnscentedPropagator::create(),
                                             MonteCarloPropagator::create(mp)};
    for (const Ptr<ErrorPropagator>& m : methods)
    {
        InputErrors e;
        e.paramCov = good;
        EXPECT_EQ(STATUS_OK, m->propagatePoint(tri, p, e).status) << m->getDefaultName();
        for (const Mat& bad : {negative, overCorrelated})
        {
            e.paramCov = bad;
            try
            {
                m->propagatePoint(tri, p, e);
                ADD_FAILURE() << m->getDefaultName() << ": no exception for a non-PSD errors.paramCov";
            }
            catch (const cv::Exception& ex)
            {
                EXPECT_NE(std::string::npos, ex.err.find("errors.paramCov must be positive semi-definite")) << ex.err;
            }
        }
    }
}

// Each outcome has its own status. A drawn calibration with a negative focal length was invalid_input, like a
// NaN pixel: it is invalid_calibration. The normal matrix H of linearization: its reciprocal condition number
// is (b/z)^2 for baseline b, so it is >= 4e-8 wherever the triangulation of the paper rig succeeds (up to
// z = 1e6 mm; beyond, triangulation itself reports no_convergence / parallel_rays): ill_conditioned (rcond
// < 1e-12, or H not positive definite, where a pseudo-inverse used to be returned with status ok) is a guard
// that the built-in models do not reach, and every depth where triangulation succeeds gives a finite positive
// covariance with status ok.
TEST(StereoUncertainty_Propagation, invalidDrawnCalibrationAndIllConditionedHaveTheirOwnStatus)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    InputErrors e;
    e.paramCov = su_test::rigCalibrationCov(*rig);
    Mat k;
    rig->getParams(k);
    e.paramCov.at<double>(0, 0) = 4 * k.at<double>(0) * k.at<double>(0);  // sigma(fx) = 2 fx: a sigma point has fx < 0
    EXPECT_EQ(STATUS_INVALID_CALIBRATION,
              UnscentedPropagator::create()->propagatePoint(tri, imagePointsOf(*rig, Vec3d(0, 0, 2000)), e).status);
    EXPECT_EQ("invalid_calibration", statusName(STATUS_INVALID_CALIBRATION));
    EXPECT_EQ("ill_conditioned", statusName(STATUS_ILL_CONDITIONED));

    const Ptr<ErrorPropagator> lin = LinearizationPropagator::create();
    int triangulated = 0;
    for (double z = 1e4; z <= 1e12; z *= 10)
    {
        const Mat p = imagePointsOf(*rig, Vec3d(0, 0, z));
        Vec3d x;
        const int st = tri->triangulatePoint(p.ptr<double>(), x);
        const PointUncertainty u = lin->propagatePoint(tri, p, InputErrors());
        if (st != STATUS_OK)
        {
            EXPECT_EQ(st, u.status) << "z = " << z;  // the triangulation's own status, never ok
            continue;
        }
        ++triangulated;
        ASSERT_EQ(STATUS_OK, u.status) << "z = " << z;
        EXPECT_TRUE(checkRange(Mat(u.covariance)) && u.covariance(2, 2) > 0) << "z = " << z;
    }
    EXPECT_EQ(3, triangulated);  // 1e4, 1e5, 1e6 mm
}

// ill_conditioned is reached where one view's image error dwarfs the other's: with sigma = 1 px in view 1 and
// s px in view 2, at (0, 0, 2000) mm the depth is resolved only through view 2, sigma_z / sigma_x ~ 1e-4 s, so the
// normal matrix's reciprocal condition is ~(1e4 / s)^2: 1e-10 at s = 1e4 px (inside kMinRcond = 1e-12: ok, finite),
// 1e-14 at s = 1e6 px (refused, where a pseudo-inverse would return a covariance with status ok). A batch row gets
// the status and NaN, as any failed row.
TEST(StereoUncertainty_Propagation, illConditionedNormalMatrixIsRefused)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Mat p = imagePointsOf(*rig, Vec3d(0, 0, 2000));
    const Ptr<ErrorPropagator> lin = LinearizationPropagator::create();
    for (const double s : {1e4, 1e6})
    {
        const Mat cov = Mat::diag((Mat_<double>(4, 1) << 1, 1, s * s, s * s));
        const Ptr<Triangulator> tri = Triangulator::create(rig, cov);
        Vec3d x;
        ASSERT_EQ(STATUS_OK, tri->triangulatePoint(p.ptr<double>(), x)) << "s = " << s;  // T itself succeeds
        const PointUncertainty u = lin->propagatePoint(tri, p, InputErrors());
        Mat means, covs, status;
        lin->propagateBatch(tri, p, InputErrors(), means, covs, noArray(), status);
        if (s < 1e5)
        {
            ASSERT_EQ(STATUS_OK, u.status);
            EXPECT_TRUE(checkRange(Mat(u.covariance)) && u.covariance(2, 2) > 1e6 * u.covariance(0, 0));
            EXPECT_EQ(STATUS_OK, status.at<int>(0));
        }
        else
        {
            EXPECT_EQ(STATUS_ILL_CONDITIONED, u.status);
            EXPECT_EQ(STATUS_ILL_CONDITIONED, status.at<int>(0));
            EXPECT_TRUE(std::isnan(means.at<double>(0, 2)) && std::isnan(covs.at<double>(0, 8)));
        }
    }
}

// MonteCarloPropagator::Params::linearStart: the same draws, solved from their linear prediction with the
// back-projections skipped where the model knows they succeed, are T's samples: the same failures, each estimate
// within 4e-12 (1 + |x|) of triangulatePoint()'s (each solve stops on a step of 1e-12 (1 + |x|), the triangulator's
// default criteria, so two solves of the same cost from different starts end a few such steps apart; 1.6e-12 and
// 2.8e-12 (1 + |x|) at worst were seen here, ~3e-9 mm at 2 m, against sigma_z ~ 3 mm). Cases: the paper rig
// at the centre and, at 5 px, at the edge of its field; a barrel rig (k1 = -0.5, the radial distortion folds at
// r_d = 0.544) at r_d ~ 0.50 in view 1 with 20 px, where samples fall beyond the fold (T fails them), others
// outside the region the model vouches for or beyond the linear regime (T solves them: there T's outcome depends
// on its start, so only a few samples take the linear start); two points at once; and stereo_calib's rational rig,
// where it does not apply (bit for bit the same). On the paper rig most samples differ from T's in their last
// bits: the linear start was taken.
TEST(StereoUncertainty_Propagation, monteCarloLinearStartGivesTsSamplesAndFailures)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Matx33d A(1000, 0, 800, 0, 1000, 600, 0, 0, 1);
    const Mat D = (Mat_<double>(1, 5) << -0.5, 0, 0, 0, 0);
    const Ptr<ImageFormationModel> barrel = PinholeRigModel::create(A, D, A, D, Size(1600, 1200), Matx33d::eye(),
                                                                    Vec3d(-100, 0, 0));
    const Ptr<ImageFormationModel> stereoCalib = su_test::stereoCalibRig();
    struct StartCase
    {
        const char* name;
        Ptr<ImageFormationModel> model;
        std::vector<Vec3d> X;
        double sigma;
        double taken;  // the share of samples that must differ in their last bits (0: none may)
        bool fails;
    };
    const std::vector<StartCase> cases = {
        {"paper rig, centre", rig, {Vec3d(0, 0, 2000)}, 1.0, 0.25, false},
        {"paper rig, field edge", rig, {Vec3d(450, 300, 2000)}, 5.0, 0.25, false},
        {"barrel rig near its fold", barrel, {Vec3d(618, 0, 1000)}, 20.0, 1e-4, true},
        {"paper rig, two points", rig, {Vec3d(-100, 50, 1500), Vec3d(200, -80, 2500)}, 1.0, 0.25, false},
        {"stereo_calib (rational)", stereoCalib, {Vec3d(2, 1, 30)}, 1.0, 0, false},
    };
    for (const StartCase& c : cases)
    {
        SCOPED_TRACE(c.name);
        const Ptr<Triangulator> tri = Triangulator::create(c.model, Mat(1, 1, CV_64F, Scalar(c.sigma * c.sigma)));
        const Mat p = imagePointsOf(*c.model, c.X);
        MonteCarloPropagator::Params mp;
        mp.numSamples = 20000;
        mp.keepSamples = true;
        const PointSetUncertainty fast = MonteCarloPropagator::create(mp)->propagatePoints(tri, p, InputErrors());
        mp.linearStart = false;
        const PointSetUncertainty t = MonteCarloPropagator::create(mp)->propagatePoints(tri, p, InputErrors());
        ASSERT_EQ(STATUS_OK, fast.status);
        ASSERT_EQ(STATUS_OK, t.status);
        EXPECT_EQ(t.monteCarlo.numFailed, fast.monteCarlo.numFailed);
        EXPECT_EQ(c.fails, t.monteCarlo.numFailed > 0) << t.monteCarlo.numFailed;
        const Mat &Yf = fast.monteCarlo.samples, &Yt = t.monteCarlo.samples;
        ASSERT_EQ(Yt.size(), Yf.size());
        double worst = 0;  // of 1 + |x|, per point
        int differ = 0;
        for (int i = 0; i < Yt.rows; ++i)
        {
            bool same = true;
            for (int a = 0; a < Yt.cols; ++a)
            {
                const int j = a / 3;
                const double size = 1 + cv::norm(Vec3d(Yt.ptr<double>(i) + 3 * j));
                worst = std::max(worst, std::abs(Yf.at<double>(i, a) - Yt.at<double>(i, a)) / size);
                same = same && Yf.at<double>(i, a) == Yt.at<double>(i, a);
            }
            differ += !same;
        }
        EXPECT_LE(worst, 4e-12);
        if (c.taken > 0)
            EXPECT_GT(differ, c.taken * Yt.rows);
        else
            EXPECT_EQ(0, differ);
    }
}

TEST(StereoUncertainty_Propagation, stereoFreeFunctionMatchesThePropagator)
{
    const Ptr<PinholeRigModel> rig = builtinModel("paper-rig").dynamicCast<PinholeRigModel>();
    Mat R, t;
    rig->getPose(1, R, t);
    const Mat p = imagePointsOf(*rig, Vec3d(20, 30, 1500));
    std::vector<Point2d> p1 = {Point2d(p.at<double>(0), p.at<double>(1))}, p2 = {Point2d(p.at<double>(2), p.at<double>(3))};
    Mat X, C, S;
    const Mat covK = su_test::rigCalibrationCov(*rig);
    estimateStereoPointUncertainty(rig->cameraMatrix(0), rig->distCoeffs(0), rig->cameraMatrix(1), rig->distCoeffs(1), R, t,
                                   p1, p2, Mat(1, 1, CV_64F, Scalar(0.25)), covK, X, C, S);
    ASSERT_EQ(STATUS_OK, S.at<int>(0));
    InputErrors errors;
    errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(0.25));
    errors.paramCov = covK;
    const PointUncertainty u = LinearizationPropagator::create()->propagatePoint(Triangulator::create(rig, errors.imagePointCov), p, errors);
    EXPECT_LE(maxAbs(C.reshape(1, 3) - Mat(u.covariance)), 1e-9 * maxAbs(Mat(u.covariance)));
    EXPECT_LE(cv::norm(Vec3d(X.at<double>(0), X.at<double>(1), X.at<double>(2)) - Vec3d(20, 30, 1500)), 1e-6);
}

TEST(StereoUncertainty_Propagation, emptyImagePointCovIsTheTriangulators)
{
    // InputErrors::imagePointCov empty: the triangulator's Sigma_p (the identity for a triangulator created
    // without one). The same numbers, bit for bit, as passing that matrix again, for every method.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Mat p = imagePointsOf(*rig, Vec3d(40, -30, 1800));
    const Mat covP = (Mat_<double>(4, 4) << 0.09, 0.02, 0, 0, 0.02, 0.04, 0, 0, 0, 0, 0.16, -0.03, 0, 0, -0.03, 0.25);
    MonteCarloPropagator::Params mp;
    mp.numSamples = 2000;
    const std::vector<Ptr<ErrorPropagator>> props = {LinearizationPropagator::create(), UnscentedPropagator::create(),
                                                     MonteCarloPropagator::create(mp)};
    for (const Mat& cov : {covP, Mat()})
    {
        const Ptr<Triangulator> tri = Triangulator::create(rig, cov);
        InputErrors implicitCov, explicitCov;
        explicitCov.imagePointCov = cov.empty() ? Mat::eye(4, 4, CV_64F) : cov;
        for (const Ptr<ErrorPropagator>& prop : props)
        {
            const PointUncertainty a = prop->propagatePoint(tri, p, implicitCov), b = prop->propagatePoint(tri, p, explicitCov);
            ASSERT_EQ(STATUS_OK, a.status) << prop->getDefaultName();
            EXPECT_EQ(0.0, cv::norm(a.mean - b.mean, NORM_INF)) << prop->getDefaultName();
            EXPECT_EQ(0.0, maxAbs(Mat(a.covariance) - Mat(b.covariance))) << prop->getDefaultName();
        }
    }
    // Given explicitly, it is the image noise and the triangulator's weights stay its own: the unweighted
    // triangulator of the anisotropic noise predicts a different covariance than the weighted one.
    InputErrors anisotropic;
    anisotropic.imagePointCov = covP;
    const Ptr<ErrorPropagator> lin = LinearizationPropagator::create();
    const PointUncertainty weighted = lin->propagatePoint(Triangulator::create(rig, covP), p, anisotropic);
    const PointUncertainty unweighted = lin->propagatePoint(Triangulator::create(rig), p, anisotropic);
    EXPECT_GT(maxAbs(Mat(weighted.covariance) - Mat(unweighted.covariance)), 1e-3 * maxAbs(Mat(weighted.covariance)));
}

/** Rays that meet behind the cameras (one disparity sign of the two): propagatePoint()'s direct path and
propagatePoints() give the same status, a failure for exactly one of the two points. */
void expectSameStatusOnBothPathsBehindTheCameras(const Ptr<ErrorPropagator>& method, const Ptr<Triangulator>& tri)
{
    int failed = 0;
    for (const Mat& q : {Mat((Mat_<double>(1, 4) << 1500, 600, 100, 600)), Mat((Mat_<double>(1, 4) << 100, 600, 1500, 600))})
    {
        const PointUncertainty a = method->propagatePoint(tri, q, InputErrors());
        EXPECT_EQ(method->propagatePoints(tri, q, InputErrors()).status, a.status) << method->getDefaultName();
        failed += a.status != STATUS_OK;
    }
    EXPECT_EQ(1, failed) << method->getDefaultName();
}

TEST(StereoUncertainty_LinearizationPropagator, directSinglePointPathEqualsTheGeneralPathBitForBit)
{
    // propagatePoint() of one point with the triangulator's own Sigma_p takes a direct path (no PointSetProblem);
    // it must give what propagatePoints() gives, bit for bit: noisy pixels (the closed-form Hessian), with and
    // without an image bias and a true point, Sigma_p in each of its forms, for both costs and a correlated
    // Sigma_p; and the statuses of failed points.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Mat covFull = (Mat_<double>(4, 4) << 1.0, 0.2, 0.05, 0, 0.2, 0.8, 0, 0.1, 0.05, 0, 1.2, -0.3, 0, 0.1, -0.3, 0.9);
    const Mat covBlocks = (Mat_<double>(4, 2) << 1.0, 0.2, 0.2, 0.8, 1.2, -0.3, -0.3, 0.9);
    const Ptr<ErrorPropagator> lin = LinearizationPropagator::create();
    RNG rng(99);
    int compared = 0;
    for (const int cost : {COST_REPROJECTION, COST_RAY_DISTANCE})
        for (int form = 0; form < 3; ++form)
        {
            Triangulator::Params params;
            params.cost = cost;
            const Mat triCov = form == 0 ? Mat(1, 1, CV_64F, Scalar(2.25)) : form == 1 ? covBlocks : covFull;
            const Ptr<Triangulator> tri = Triangulator::create(rig, triCov, params);
            for (int i = 0; i < 20; ++i)
            {
                const Vec3d X(rng.uniform(-300., 500.), rng.uniform(-400., 400.), rng.uniform(1000., 3000.));
                Mat p = imagePointsOf(*rig, X).reshape(1, 1).clone();
                for (int c = 0; c < 4; ++c)
                    p.at<double>(c) += rng.gaussian(1.5);
                InputErrors errors;
                if (i % 2)
                    errors.imagePointCov = triCov;
                if (i % 3 == 0)
                    errors.imagePointBias = (Mat_<double>(1, 4) << 0.3, -0.2, 0.1, 0.25);
                const Mat truth = i % 4 == 0 ? Mat(Vec3d(X)).reshape(1, 1) : Mat();
                const PointUncertainty a = lin->propagatePoint(tri, p, errors, truth);
                const PointSetUncertainty b = lin->propagatePoints(tri, p, errors, truth);
                ASSERT_EQ(b.status, a.status);
                ASSERT_EQ(STATUS_OK, a.status);
                const PointUncertainty bp = b.point(0);
                for (int r = 0; r < 3; ++r)
                {
                    EXPECT_EQ(bp.mean[r], a.mean[r]);
                    EXPECT_EQ(bp.bias[r], a.bias[r]);
                    for (int c = 0; c < 3; ++c)
                        EXPECT_EQ(bp.covariance(r, c), a.covariance(r, c));
                }
                ++compared;
            }
        }
    EXPECT_EQ(120, compared);
    expectSameStatusOnBothPathsBehindTheCameras(lin, Triangulator::create(rig));
}

// ---- the figures with 10^5-10^6 samples (minutes): run with --gtest_also_run_disabled_tests ----

TEST(StereoUncertainty_UnscentedPropagator, directSinglePointPathEqualsTheGeneralPathBitForBit)
{
    // propagatePoint() of one point without calibration error and with the triangulator's own Sigma_p takes a
    // direct path (no PointSetProblem); it must give what propagatePoints() gives, bit for bit, as must each row
    // of propagateBatch(): the paper rig with both costs and each form of Sigma_p, the endoscope (ray tracing),
    // an image bias and a true point on some points, two sets of UT parameters; and the statuses of failed points.
    const Mat covFull = (Mat_<double>(4, 4) << 1.0, 0.2, 0.05, 0, 0.2, 0.8, 0, 0.1, 0.05, 0, 1.2, -0.3, 0, 0.1, -0.3, 0.9);
    const Mat covBlocks = (Mat_<double>(4, 2) << 1.0, 0.2, 0.2, 0.8, 1.2, -0.3, -0.3, 0.9);
    UnscentedPropagator::Params wide;
    wide.alpha = 1;
    wide.kappa = 0.5;
    RNG rng(7);
    int compared = 0;
    for (const char* name : {"paper-rig", "paper-endoscope"})
        for (int setting = 0; setting < 6; ++setting)
        {
            const bool rig = std::string(name) == "paper-rig";
            if (!rig && setting > 1)
                break;
            const Ptr<ImageFormationModel> model = builtinModel(name);
            Triangulator::Params params;
            params.cost = rig && setting % 2 ? COST_RAY_DISTANCE : COST_DEFAULT;
            const int form = rig ? setting / 2 : setting;
            const double sp = rig ? 1.5 : 0.3;
            const Mat triCov = form == 0 ? Mat(1, 1, CV_64F, Scalar(sp * sp)) : form == 1 ? covBlocks * (sp * sp) : covFull * (sp * sp);
            const Ptr<Triangulator> tri = Triangulator::create(model, triCov, params);
            const Ptr<ErrorPropagator> ut = UnscentedPropagator::create(setting % 3 == 2 ? wide : UnscentedPropagator::Params());
            Mat P(12, 4, CV_64F), truths(12, 3, CV_64F);
            for (int i = 0; i < P.rows; ++i)
            {
                const Vec3d X = rig ? Vec3d(rng.uniform(-300., 500.), rng.uniform(-400., 400.), rng.uniform(1000., 3000.))
                                    : Vec3d(rng.uniform(-2., 2.), rng.uniform(-2., 2.), rng.uniform(20., 40.));
                imagePointsOf(*model, X).reshape(1, 1).copyTo(P.row(i));
                for (int c = 0; c < 4; ++c)
                    P.at<double>(i, c) += rng.gaussian(sp);
                Mat(X).reshape(1, 1).copyTo(truths.row(i));
            }
            for (int i = 0; i < P.rows; ++i)
            {
                InputErrors errors;
                if (i % 2)
                    errors.imagePointCov = triCov;
                if (i % 3 == 0)
                    errors.imagePointBias = (Mat_<double>(1, 4) << 0.3, -0.2, 0.1, 0.25) * sp;
                const Mat truth = i % 4 == 0 ? truths.row(i) : Mat();
                const PointUncertainty a = ut->propagatePoint(tri, P.row(i), errors, truth);
                const PointSetUncertainty b = ut->propagatePoints(tri, P.row(i), errors, truth);
                ASSERT_EQ(b.status, a.status) << name << " " << setting << " " << i;
                ASSERT_EQ(STATUS_OK, a.status) << name << " " << setting << " " << i;
                const PointUncertainty bp = b.point(0);
                EXPECT_EQ(0.0, cv::norm(bp.mean - a.mean, NORM_INF));
                EXPECT_EQ(0.0, cv::norm(bp.bias - a.bias, NORM_INF));
                EXPECT_EQ(0.0, maxAbs(Mat(bp.covariance) - Mat(a.covariance)));
                ++compared;
            }
            InputErrors errors;
            errors.imagePointCov = triCov;
            Mat means, covs;
            ut->propagateBatch(tri, P, errors, means, covs);
            for (int i = 0; i < P.rows; ++i)
            {
                const PointSetUncertainty b = ut->propagatePoints(tri, P.row(i), errors);
                EXPECT_EQ(0.0, maxAbs(means.row(i) - b.mean));
                EXPECT_EQ(0.0, maxAbs(covs.row(i) - b.covariance.reshape(1, 1)));
            }
        }
    EXPECT_EQ(12 * 8, compared);
    expectSameStatusOnBothPathsBehindTheCameras(UnscentedPropagator::create(),
                                                Triangulator::create(builtinModel("paper-rig")));
}

TEST(StereoUncertainty_Propagation, batchIsTheSameOnOneAndTwoThreads)
{
    // propagateBatch() splits its rows over the threads (cv::parallel_for_): every figure and status must be the
    // same to the bit on 1 and on 2 threads, for the linearization and the UT, without and with calibration error.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    RNG rng(31);
    Mat P(40, 4, CV_64F);
    for (int i = 0; i < P.rows; ++i)
    {
        imagePointsOf(*rig, Vec3d(rng.uniform(-300., 500.), rng.uniform(-400., 400.), rng.uniform(1000., 3000.)))
            .reshape(1, 1).copyTo(P.row(i));
        for (int c = 0; c < 4; ++c)
            P.at<double>(i, c) += rng.gaussian(1.0);
    }
    P.at<double>(7, 2) = std::numeric_limits<double>::quiet_NaN();  // a row with its own status
    const int threads = getNumThreads();
    for (const Ptr<ErrorPropagator>& prop : {Ptr<ErrorPropagator>(LinearizationPropagator::create()),
                                             Ptr<ErrorPropagator>(UnscentedPropagator::create())})
        for (const bool calibration : {false, true})
        {
            InputErrors errors;
            if (calibration)
                errors.paramCov = relativeParamCov(*rig);
            Mat means[2], covs[2], biases[2], status[2];
            for (int t = 0; t < 2; ++t)
            {
                setNumThreads(t == 0 ? 1 : std::max(2, threads));
                prop->propagateBatch(tri, P, errors, means[t], covs[t], biases[t], status[t]);
            }
            setNumThreads(threads);
            SCOPED_TRACE(prop->getDefaultName() + (calibration ? " with Sigma_k" : ""));
            EXPECT_EQ(1, countNonZero(status[0] != STATUS_OK));
            EXPECT_EQ(0, countNonZero(status[0] != status[1]));
            // NaN rows compare unequal to themselves: compare the bits.
            for (const auto& m : {std::make_pair(means[0], means[1]), std::make_pair(covs[0], covs[1]),
                                  std::make_pair(biases[0], biases[1])})
                EXPECT_EQ(0, std::memcmp(m.first.data, m.second.data, m.first.total() * m.first.elemSize()));
        }
}

TEST(StereoUncertainty_Propagation, paramCovChangedInPlaceIsCheckedAgain)
{
    // Sigma_k is checked, and its square root taken, once per thread for the last matrix seen: a matrix changed in
    // place between calls (same buffer, other values) must be taken as the new one, and an invalid one rejected.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat p = imagePointsOf(*rig, Vec3d(60, -40, 1500));
    const Ptr<ErrorPropagator> ut = UnscentedPropagator::create();
    InputErrors errors;
    errors.paramCov = relativeParamCov(*rig);
    const PointUncertainty before = ut->propagatePoint(tri, p, errors);
    errors.paramCov.at<double>(0, 0) *= 100;  // fx of view 0: sigma x 10
    const PointUncertainty changed = ut->propagatePoint(tri, p, errors);
    InputErrors other;
    other.paramCov = relativeParamCov(*rig) * 2;
    ut->propagatePoint(tri, p, other);  // another Sigma_k in between: the next call checks its matrix anew
    InputErrors fresh;
    fresh.paramCov = errors.paramCov.clone();
    const PointUncertainty expected = ut->propagatePoint(tri, p, fresh);
    ASSERT_EQ(STATUS_OK, changed.status);
    EXPECT_GT(maxAbs(Mat(changed.covariance) - Mat(before.covariance)), 1e-3 * maxAbs(Mat(before.covariance)));
    EXPECT_EQ(0.0, maxAbs(Mat(changed.covariance) - Mat(expected.covariance)));
    EXPECT_EQ(0.0, cv::norm(changed.mean - expected.mean, NORM_INF));
    errors.paramCov.at<double>(1, 1) = -1;  // no longer a covariance
    EXPECT_THROW(ut->propagatePoint(tri, p, errors), cv::Exception);
    errors.paramCov.at<double>(1, 1) = fresh.paramCov.at<double>(1, 1);
    const PointUncertainty again = ut->propagatePoint(tri, p, errors);
    EXPECT_EQ(0.0, maxAbs(Mat(again.covariance) - Mat(expected.covariance)));
}

TEST(StereoUncertainty_Propagation, paramCovCheckedAgainForAModelOfAnotherSize)
{
    // The per-thread cache of the checked Sigma_k is keyed on its bytes, but the check is also of its size against
    // the model's numParams(): the same bytes given with a model of another size must be rejected as they are on
    // a fresh thread. Before the fix, a 4 x 4 Sigma_k seen with the 4-parameter AffineRig was taken for the paper
    // rig's 24 parameters (the other 20 then exact, status ok), and a 24 x 24 one for AffineRig (indices past k).
    const Ptr<ImageFormationModel> affine = affineRig(), rig = builtinModel("paper-rig");
    const Ptr<Triangulator> triAffine = Triangulator::create(affine), triRig = Triangulator::create(rig);
    const Mat pAffine = imagePointsOf(*affine, Vec3d(1, 2, 3)), pRig = imagePointsOf(*rig, Vec3d(60, -40, 1500));
    ASSERT_NE(affine->numParams(), rig->numParams());
    for (const Ptr<ErrorPropagator>& prop : {Ptr<ErrorPropagator>(LinearizationPropagator::create()),
                                             Ptr<ErrorPropagator>(UnscentedPropagator::create())})
    {
        SCOPED_TRACE(prop->getDefaultName());
        InputErrors small, large;
        small.paramCov = relativeParamCov(*affine);
        large.paramCov = relativeParamCov(*rig);
        ASSERT_EQ(STATUS_OK, prop->propagatePoint(triAffine, pAffine, small).status);
        EXPECT_THROW(prop->propagatePoint(triRig, pRig, small), cv::Exception);
        ASSERT_EQ(STATUS_OK, prop->propagatePoint(triRig, pRig, large).status);
        EXPECT_THROW(prop->propagatePoint(triAffine, pAffine, large), cv::Exception);
    }
}

TEST(StereoUncertainty_Propagation, DISABLED_methodsWithinOnePercentOfMillionSampleMonteCarlo)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    checkMethodsAgainstMonteCarlo(rig, {{Vec3d(50, 0, 1000), 1.0}, {Vec3d(-50, 0, 3000), 1.0}, {Vec3d(350, 250, 3000), 1.0}},
                                  1000000, 0.01);
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    checkMethodsAgainstMonteCarlo(endo, {{Vec3d(0, 0, 10), 0.3}, {Vec3d(0, 0, 40), 0.3}, {Vec3d(8, 4, 30), 0.3}}, 1000000, 0.01);
}

}  // namespace
}  // namespace opencv_test
