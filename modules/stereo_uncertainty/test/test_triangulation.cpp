// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "test_precomp.hpp"

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;

// Noise-free points must come back to this (mm): the requirement. The solver stops on a relative
// step of 1e-12 of 1 + |x| (3e-9 mm at 3000 mm), far inside it.
const double kNoiseFreeTolMm = 1e-8;

Ptr<ImageFormationModel> paperRig() { return builtinModel("paper-rig"); }

//! Stacked image points (u0, v0, u1, v1, ...) of a world point in every view; false if any view fails.
bool projectAll(const ImageFormationModel& model, const Vec3d& X, std::vector<double>& p)
{
    p.assign(2 * model.numViews(), 0.0);
    for (int i = 0; i < model.numViews(); ++i)
    {
        Vec2d q;
        if (model.projectPoint(i, X, q) != STATUS_OK || !model.isInImage(i, Point2d(q[0], q[1])))
            return false;
        p[2 * i] = q[0];
        p[2 * i + 1] = q[1];
    }
    return true;
}

//! Points spread over the paper rig's working volume (z 1000..3000 mm) that both cameras see.
std::vector<Vec3d> rigVolume(const ImageFormationModel& model)
{
    std::vector<Vec3d> pts;
    std::vector<double> p;
    for (double z = 1000; z <= 3000; z += 250)
        for (double fx = -0.8; fx <= 0.81; fx += 0.4)
            for (double fy = -0.8; fy <= 0.81; fy += 0.4)
            {
                // Spread across the common field: half-width of the field is about 0.19 z (22 deg).
                const Vec3d X(100 + fx * 0.17 * z, fy * 0.17 * z, z);
                if (projectAll(model, X, p))
                    pts.push_back(X);
            }
    return pts;
}

/** Independent evaluation of the paper's costs at x, for the optimality checks: eq. (4) directly, and
eq. (6)-(7) literally with the 3N x 3N pseudo-inverse of Sigma_b (not the 2-D reduction of the library). */
double paperCost(const ImageFormationModel& model, int cost, const std::vector<double>& p, const Mat& covP,
                 const Vec3d& x)
{
    const int n = model.numViews();
    if (cost == COST_REPROJECTION)
    {
        Mat e(2 * n, 1, CV_64F);
        for (int i = 0; i < n; ++i)
        {
            Vec2d q;
            EXPECT_EQ(STATUS_OK, model.projectPoint(i, x, q));
            e.at<double>(2 * i) = p[2 * i] - q[0];
            e.at<double>(2 * i + 1) = p[2 * i + 1] - q[1];
        }
        return Mat(e.t() * covP.inv() * e).at<double>(0);
    }
    Mat b(3 * n, 1, CV_64F), dbdp = Mat::zeros(3 * n, 2 * n, CV_64F);
    for (int i = 0; i < n; ++i)
    {
        Ray ray;
        Matx<double, 6, 2> J;
        EXPECT_EQ(STATUS_OK, model.backprojectPoint(i, Vec2d(p[2 * i], p[2 * i + 1]), ray, &J));
        const Vec3d d = ray.c - x;
        const Vec3d bi = d - ray.v * ray.v.dot(d);
        // db/dc = I - v v^T, db/dv = -(v d^T + (v.d) I)
        const Matx33d dbdc = Matx33d::eye() - ray.v * ray.v.t();
        const Matx33d dbdv = -1.0 * (ray.v * d.t() + ray.v.dot(d) * Matx33d::eye());
        const Matx32d dbdpi = dbdc * J.get_minor<3, 2>(0, 0) + dbdv * J.get_minor<3, 2>(3, 0);
        for (int a = 0; a < 3; ++a)
        {
            b.at<double>(3 * i + a) = bi[a];
            for (int c = 0; c < 2; ++c)
                dbdp.at<double>(3 * i + a, 2 * i + c) = dbdpi(a, c);
        }
    }
    const Mat covB = dbdp * covP * dbdp.t();
    Mat covBpinv;
    invert(covB, covBpinv, DECOMP_SVD);
    return Mat(b.t() * covBpinv * b).at<double>(0);
}

//! With either cost (weights sigma_p^2 I), every noise-free point comes back to within kNoiseFreeTolMm.
void expectNoiseFreePointsComeBack(const Ptr<ImageFormationModel>& model, double sigmaP, const std::vector<Vec3d>& pts)
{
    for (int cost : {COST_REPROJECTION, COST_RAY_DISTANCE})
    {
        Triangulator::Params params;
        params.cost = cost;
        const Ptr<Triangulator> tri = Triangulator::create(model, Mat(1, 1, CV_64F, Scalar(sigmaP * sigmaP)), params);
        double worst = 0;
        for (const Vec3d& X : pts)
        {
            std::vector<double> p;
            ASSERT_TRUE(projectAll(*model, X, p));
            Vec3d x;
            ASSERT_EQ(STATUS_OK, tri->triangulatePoint(p.data(), x)) << "cost " << cost << " X " << X;
            worst = std::max(worst, cv::norm(x - X));
        }
        EXPECT_LT(worst, kNoiseFreeTolMm) << "cost " << cost;
    }
}

TEST(StereoUncertainty_Triangulator, noiseFreePointsComeBackOnPaperRig)
{
    const Ptr<ImageFormationModel> rig = paperRig();
    const std::vector<Vec3d> pts = rigVolume(*rig);
    ASSERT_GT(pts.size(), 100u);
    expectNoiseFreePointsComeBack(rig, 1.0, pts);
}

//! Points over the paper endoscope's working volume (z 10..40 mm) that both channels see.
std::vector<Vec3d> endoscopeVolume(const ImageFormationModel& model)
{
    std::vector<Vec3d> pts;
    std::vector<double> p;
    for (double z = 10; z <= 40; z += 2.5)
        for (double fx = -0.5; fx <= 0.51; fx += 0.125)
            for (double fy = -0.5; fy <= 0.51; fy += 0.25)
            {
                const Vec3d X(fx * z, fy * z, z);
                if (projectAll(model, X, p))
                    pts.push_back(X);
            }
    return pts;
}

TEST(StereoUncertainty_Triangulator, noiseFreePointsComeBackOnPaperEndoscope)
{
    // Both costs on the prism model: the ray distance (eq. 6, its default) and the reprojection error
    // (eq. 4, through ray aiming).
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const std::vector<Vec3d> pts = endoscopeVolume(*endo);
    ASSERT_GT(pts.size(), 150u);
    expectNoiseFreePointsComeBack(endo, 0.3, pts);
    EXPECT_EQ((int)COST_RAY_DISTANCE, Triangulator::create(endo)->getCost());
}

TEST(StereoUncertainty_Triangulator, costsAgreeToFirstOrderOnPaperEndoscope)
{
    // sigma_p = 0.3 px (the paper's): the two ML costs differ by a second-order amount, a small fraction of
    // the point's first-order sigma_z (0.037..0.625 mm over 10..40 mm, prism-model.md); here < 2% of a
    // lower bound of it, sigma_z(z) >= 0.0370 (z/10)^2 mm.
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    RNG rng(5);
    const double sigma = 0.3;
    Triangulator::Params pr, pb;
    pr.cost = COST_REPROJECTION;
    pb.cost = COST_RAY_DISTANCE;
    const Mat cov = Mat(1, 1, CV_64F, Scalar(sigma * sigma));
    const Ptr<Triangulator> tr = Triangulator::create(endo, cov, pr), tb = Triangulator::create(endo, cov, pb);
    double worstRatio = 0;
    for (const Vec3d& X : endoscopeVolume(*endo))
    {
        std::vector<double> p;
        ASSERT_TRUE(projectAll(*endo, X, p));
        for (double& v : p)
            v += rng.gaussian(sigma);
        Vec3d xr, xb;
        ASSERT_EQ(STATUS_OK, tr->triangulatePoint(p.data(), xr));
        ASSERT_EQ(STATUS_OK, tb->triangulatePoint(p.data(), xb));
        const double sigmaZ = 0.0370 * std::pow(X[2] / 10, 2);
        worstRatio = std::max(worstRatio, cv::norm(xr - xb) / sigmaZ);
    }
    std::cout << "largest |x(eq.4) - x(eq.6)| / sigma_z: " << worstRatio << std::endl;
    EXPECT_LT(worstRatio, 0.02);
}

TEST(StereoUncertainty_Triangulator, defaultCostIsReprojectionForPinhole)
{
    EXPECT_EQ((int)COST_REPROJECTION, Triangulator::create(paperRig())->getCost());
}

TEST(StereoUncertainty_Triangulator, optimumHasZeroGradient)
{
    // At the minimizer the gradient of the paper's cost, evaluated independently (eq. (4); eq. (6)-(7) with the
    // 3N x 3N pseudo-inverse), vanishes. Central differences with step h on a cost of size ~chi2 have
    // truncation error O(h^2 C''') and rounding error O(eps C / h); with h = 1e-4 mm both are far below the
    // gradient a displacement of 1e-6 mm from the optimum would give (C'' * 1e-6 ~ 1e-6 * C'' ), so we compare
    // the gradient with C'' * 1e-6 mm, C'' estimated by the same differences.
    const Ptr<ImageFormationModel> rig = paperRig();
    RNG rng(20181206);
    const double sigma = 1.0;
    const Mat covP = Mat::eye(4, 4, CV_64F) * sigma * sigma;
    for (int cost : {COST_REPROJECTION, COST_RAY_DISTANCE})
    {
        Triangulator::Params params;
        params.cost = cost;
        const Ptr<Triangulator> tri = Triangulator::create(rig, covP, params);
        for (const Vec3d& X : {Vec3d(100, 0, 1000), Vec3d(-150, 200, 2500), Vec3d(300, -300, 3000)})
        {
            std::vector<double> p;
            ASSERT_TRUE(projectAll(*rig, X, p));
            for (double& v : p)
                v += rng.gaussian(sigma);
            Vec3d x;
            ASSERT_EQ(STATUS_OK, tri->triangulatePoint(p.data(), x));
            const double h = 1e-4;
            for (int a = 0; a < 3; ++a)
            {
                Vec3d xp = x, xm = x;
                xp[a] += h;
                xm[a] -= h;
                const double cp = paperCost(*rig, cost, p, covP, xp), cm = paperCost(*rig, cost, p, covP, xm),
                             c0 = paperCost(*rig, cost, p, covP, x);
                const double grad = (cp - cm) / (2 * h), curv = (cp - 2 * c0 + cm) / (h * h);
                EXPECT_LT(std::abs(grad), curv * 1e-6) << "cost " << cost << " axis " << a << " X " << X;
            }
        }
    }
}

/** Maximum likelihood (eq. (4)) against cv::undistortPoints + cv::triangulatePoints (linear DLT) on the same
noisy pixels (sigma = 1 px) of points over the working volume of a rig: our squared error to the truth is lower
on average. The comparison is paired (same pixels): the mean of e_DLT^2 - e_ours^2 must exceed 3 of its own
standard errors (minZ = 3), so the test states a statistically significant improvement, not a lucky draw; with
minZ = -3 it states that ours is not worse. */
void expectLowerErrorThanDlt(const Ptr<PinholeRigModel>& pin, int reps, double minZ, double sigma1 = 1.0,
                             double sigma2 = 1.0)
{
    const std::vector<Vec3d> pts = rigVolume(*pin);
    RNG rng(7);
    std::vector<Point2d> u1, u2;
    std::vector<Vec3d> truth;
    for (int rep = 0; rep < reps; ++rep)
        for (const Vec3d& X : pts)
        {
            std::vector<double> p;
            ASSERT_TRUE(projectAll(*pin, X, p));
            // Draws in sequence (second coordinate first, the order g++ evaluated the former arguments in):
            // the same data with every compiler.
            const double v1 = rng.gaussian(sigma1), u1n = rng.gaussian(sigma1);
            u1.emplace_back(p[0] + u1n, p[1] + v1);
            const double v2 = rng.gaussian(sigma2), u2n = rng.gaussian(sigma2);
            u2.emplace_back(p[2] + u2n, p[3] + v2);
            truth.push_back(X);
        }
    Mat R, t;
    pin->getPose(1, R, t);
    Mat ours, status;
    const Mat cov = (Mat_<double>(4, 2) << sigma1 * sigma1, 0, 0, sigma1 * sigma1, sigma2 * sigma2, 0, 0, sigma2 * sigma2);
    triangulateStereoPoints(pin->cameraMatrix(0), pin->distCoeffs(0), pin->cameraMatrix(1), pin->distCoeffs(1), R, t,
                            u1, u2, ours, status, cov);
    std::vector<Point2d> n1, n2;
    const TermCriteria tight(TermCriteria::COUNT | TermCriteria::EPS, 100, 1e-14);
    undistortPoints(u1, n1, pin->cameraMatrix(0), pin->distCoeffs(0), noArray(), noArray(), tight);
    undistortPoints(u2, n2, pin->cameraMatrix(1), pin->distCoeffs(1), noArray(), noArray(), tight);
    Mat P1 = Mat::eye(3, 4, CV_64F), P2(3, 4, CV_64F);
    R.copyTo(P2.colRange(0, 3));
    t.copyTo(P2.col(3));
    Mat X4;
    cv::triangulatePoints(P1, P2, n1, n2, X4);
    double sumD = 0, sumD2 = 0, seOurs = 0, seDlt = 0;
    const int n = (int)truth.size();
    for (int i = 0; i < n; ++i)
    {
        ASSERT_EQ(STATUS_OK, status.at<int>(i));
        const Vec3d o(ours.at<double>(i, 0), ours.at<double>(i, 1), ours.at<double>(i, 2));
        const double w = X4.at<double>(3, i);
        const Vec3d d(X4.at<double>(0, i) / w, X4.at<double>(1, i) / w, X4.at<double>(2, i) / w);
        const double eo = std::pow(cv::norm(o - truth[i]), 2), ed = std::pow(cv::norm(d - truth[i]), 2);
        seOurs += eo;
        seDlt += ed;
        sumD += ed - eo;
        sumD2 += (ed - eo) * (ed - eo);
    }
    const double meanD = sumD / n, sdD = std::sqrt((sumD2 - n * meanD * meanD) / (n - 1));
    const double z = meanD / (sdD / std::sqrt((double)n));
    std::cout << "RMS error over " << n << " points: ours " << std::sqrt(seOurs / n) << " mm, DLT "
              << std::sqrt(seDlt / n) << " mm; paired improvement z = " << z << std::endl;
    EXPECT_GT(z, minZ);
}

TEST(StereoUncertainty_Triangulator, notWorseThanOpenCVTriangulatePointsOnPaperRig)
{
    // On the paper's symmetric rig (equal lenses, mild distortion) DLT on undistorted points is nearly
    // efficient: the measured improvement is about 1e-4 of the RMS error, below what 3700 points resolve
    // (z ~ 1). So here we assert only that ours is not worse; the next test shows the improvement.
    expectLowerErrorThanDlt(paperRig().dynamicCast<PinholeRigModel>(), 20, -3.0);
}

TEST(StereoUncertainty_Triangulator, lowerErrorThanOpenCVTriangulatePointsWithUnequalNoise)
{
    // One camera noisier than the other (sigma 0.3 px and 1.5 px): DLT weights both views alike, the
    // Mahalanobis reprojection error of eq. (4) weights them by their covariance. With two views only one of
    // the four image coordinates is redundant (the epipolar direction), so the gain is small (~0.1% of the
    // RMS error, dominated by depth) but systematic: 3700 paired points resolve it at z ~ 6.
    expectLowerErrorThanDlt(paperRig().dynamicCast<PinholeRigModel>(), 20, 3.0, 0.3, 1.5);
}

TEST(StereoUncertainty_Triangulator, costsAgreeToFirstOrderOnNoisyData)
{
    // Both costs are maximum-likelihood to first order, so their estimates differ by a second-order amount:
    // for sigma_p = 0.1 px the difference must be a small fraction of the point's own sigma (here < 2%,
    // a generous multiple of (sigma_p * curvature) ~ 1e-3 of sigma).
    const Ptr<ImageFormationModel> rig = paperRig();
    RNG rng(11);
    const double sigma = 0.1;
    Triangulator::Params pr, pb;
    pr.cost = COST_REPROJECTION;
    pb.cost = COST_RAY_DISTANCE;
    const Mat cov = Mat(1, 1, CV_64F, Scalar(sigma * sigma));
    const Ptr<Triangulator> tr = Triangulator::create(rig, cov, pr), tb = Triangulator::create(rig, cov, pb);
    for (const Vec3d& X : rigVolume(*rig))
    {
        std::vector<double> p;
        ASSERT_TRUE(projectAll(*rig, X, p));
        for (double& v : p)
            v += rng.gaussian(sigma);
        Vec3d xr, xb;
        ASSERT_EQ(STATUS_OK, tr->triangulatePoint(p.data(), xr));
        ASSERT_EQ(STATUS_OK, tb->triangulatePoint(p.data(), xb));
        // sigma_z at z with baseline B, focal f: z^2 sigma_p / (f B) ~ first-order depth error.
        const double sigmaZ = X[2] * X[2] * sigma * std::sqrt(2.0) / (4166.67 * 200.0);
        EXPECT_LT(cv::norm(xr - xb), 0.02 * sigmaZ) << X;
    }
}

TEST(StereoUncertainty_Triangulator, resultIndependentOfThreadCount)
{
    const Ptr<ImageFormationModel> rig = paperRig();
    RNG rng(3);
    const std::vector<Vec3d> pts = rigVolume(*rig);
    Mat P((int)pts.size(), 4, CV_64F);
    for (int i = 0; i < P.rows; ++i)
    {
        std::vector<double> p;
        ASSERT_TRUE(projectAll(*rig, pts[i], p));
        for (int a = 0; a < 4; ++a)
            P.at<double>(i, a) = p[a] + rng.gaussian(1.0);
    }
    const int threads = getNumThreads();
    Mat X1, X2, S1, S2;
    setNumThreads(1);
    triangulatePoints(rig, P, X1, S1);
    setNumThreads(std::max(2, threads));
    triangulatePoints(rig, P, X2, S2);
    setNumThreads(threads);
    EXPECT_EQ(0, cv::norm(X1, X2, NORM_INF));
    EXPECT_EQ(0, cv::norm(S1, S2, NORM_INF));
}

TEST(StereoUncertainty_Triangulator, batchKeepsGoingPastInvalidInput)
{
    const Ptr<ImageFormationModel> rig = paperRig();
    std::vector<double> p;
    ASSERT_TRUE(projectAll(*rig, Vec3d(50, 20, 2000), p));
    Mat P(3, 4, CV_64F);
    for (int r = 0; r < 3; ++r)
        for (int a = 0; a < 4; ++a)
            P.at<double>(r, a) = p[a];
    P.at<double>(1, 2) = std::numeric_limits<double>::quiet_NaN();
    Mat X, S;
    triangulatePoints(rig, P, X, S);
    EXPECT_EQ(STATUS_OK, S.at<int>(0));
    EXPECT_EQ(STATUS_INVALID_INPUT, S.at<int>(1));
    EXPECT_EQ(STATUS_OK, S.at<int>(2));
    EXPECT_TRUE(std::isnan(X.at<double>(1, 0)));
    EXPECT_LT(std::abs(X.at<double>(2, 2) - 2000), kNoiseFreeTolMm);
}

TEST(StereoUncertainty_Triangulator, parallelRays)
{
    // Two coincident cameras: every pair of matching pixels gives the same ray twice.
    const Mat K = (Mat_<double>(3, 3) << 1000, 0, 320, 0, 1000, 240, 0, 0, 1);
    const Ptr<PinholeRigModel> rig = PinholeRigModel::create(K, noArray(), K, noArray(), Size(640, 480),
                                                             Mat::eye(3, 3, CV_64F), Mat::zeros(3, 1, CV_64F));
    const double p[4] = {300, 200, 300, 200};
    Vec3d x;
    for (int cost : {COST_REPROJECTION, COST_RAY_DISTANCE})
    {
        Triangulator::Params params;
        params.cost = cost;
        EXPECT_EQ(STATUS_PARALLEL_RAYS, Triangulator::create(rig, noArray(), params)->triangulatePoint(p, x));
    }
}

TEST(StereoUncertainty_Triangulator, pointBehindView)
{
    // Parallel cameras 200 mm apart; the left pixel looks left and the right pixel looks right, so the rays
    // diverge and their closest point lies behind both cameras.
    const Mat K = (Mat_<double>(3, 3) << 1000, 0, 320, 0, 1000, 240, 0, 0, 1);
    const Ptr<PinholeRigModel> rig = PinholeRigModel::create(K, noArray(), K, noArray(), Size(640, 480),
                                                             Mat::eye(3, 3, CV_64F), Mat((Mat_<double>(3, 1) << -200, 0, 0)));
    const double p[4] = {220, 240, 420, 240};
    Vec3d x;
    for (int cost : {COST_REPROJECTION, COST_RAY_DISTANCE})
    {
        Triangulator::Params params;
        params.cost = cost;
        EXPECT_EQ(STATUS_BEHIND_VIEW, Triangulator::create(rig, noArray(), params)->triangulatePoint(p, x)) << cost;
    }
}

// stereo_calib's rig (lengths in squares). X = (-17, 0, 15) is inside view 0's fold radius (r = 1.13 < 1.165)
// and beyond view 1's (r = 1.36 > 1.313): cv::projectPoints still gives view 1 a pixel, the image of another
// direction, and with it the reprojection cost has an exact zero at X. No point beyond a fold may come back
// as a result. Y = (-15.5, 0, 15) is inside both (view 1: r = 1.26, near the pole of its rational factor,
// where its pixel u2 = -1021 lies 1e3 px left of the image): its pixels must triangulate back to Y (an undistortion
// started at the distorted point, beyond the pole, used to fail there with no_convergence).
TEST(StereoUncertainty_Triangulator, pointsNearTheFoldComeBackAndNoneBeyond)
{
    const Ptr<PinholeRigModel> rig = su_test::stereoCalibRig();
    const Vec3d X(-17, 0, 15);
    Vec2d p0;
    ASSERT_EQ(STATUS_OK, rig->projectPoint(0, X, p0));
    Vec2d q;
    EXPECT_EQ(STATUS_DISTORTION_FOLD, rig->projectPoint(1, X, q));
    Mat R, t;
    rig->getPose(1, R, t);
    Vec3d rvec;
    Rodrigues(R, rvec);
    std::vector<Point2d> folded;
    projectPoints(std::vector<Point3d>{Point3d(X)}, rvec, t, rig->cameraMatrix(1), rig->distCoeffs(1), folded);
    const double p[4] = {p0[0], p0[1], folded[0].x, folded[0].y};
    Vec3d x;
    const int st = Triangulator::create(rig, noArray())->triangulatePoint(p, x);
    if (st == STATUS_OK)
    {
        EXPECT_GT(cv::norm(x - X), 1e-3) << "the folded point came back";
        for (int view = 0; view < 2; ++view)
            EXPECT_EQ(STATUS_OK, rig->projectPoint(view, x, q)) << "view " << view;
    }
    // Consistent pixels of a point inside both fold radii near the edge come back.
    const Vec3d Y(-15.5, 0, 15);
    double py[4];
    for (int view = 0; view < 2; ++view)
    {
        ASSERT_EQ(STATUS_OK, rig->projectPoint(view, Y, q)) << "view " << view;
        py[2 * view] = q[0];
        py[2 * view + 1] = q[1];
    }
    ASSERT_EQ(STATUS_OK, Triangulator::create(rig, noArray())->triangulatePoint(py, x));
    EXPECT_LT(cv::norm(x - Y), kNoiseFreeTolMm);
}

TEST(StereoUncertainty_Triangulator, badArgumentsNameTheArgument)
{
    const Ptr<ImageFormationModel> rig = paperRig();
    auto expectThrowMentioning = [](const std::function<void()>& f, const std::string& what) {
        try
        {
            f();
            ADD_FAILURE() << "no exception; expected one mentioning " << what;
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(std::string::npos, e.err.find(what)) << e.err;
        }
    };
    expectThrowMentioning([&] { Triangulator::create(Ptr<ImageFormationModel>()); }, "model");
    expectThrowMentioning([&] { Triangulator::create(rig, Mat::eye(3, 3, CV_64F)); }, "imagePointCov");
    expectThrowMentioning([&] { Triangulator::create(rig, -Mat::eye(4, 4, CV_64F)); }, "imagePointCov");
    expectThrowMentioning([&] { Triangulator::create(rig, Mat(1, 1, CV_64F, Scalar(0.0))); }, "imagePointCov");
    Mat asym = Mat::eye(4, 4, CV_64F);
    asym.at<double>(0, 1) = 0.5;
    expectThrowMentioning([&] { Triangulator::create(rig, asym); }, "symmetric");
    Mat nanCov = Mat::eye(4, 4, CV_64F);
    nanCov.at<double>(2, 2) = std::numeric_limits<double>::quiet_NaN();
    expectThrowMentioning([&] { Triangulator::create(rig, nanCov); }, "finite");
    Triangulator::Params bad;
    bad.cost = 7;
    expectThrowMentioning([&] { Triangulator::create(rig, noArray(), bad); }, "params.cost");
    Mat X;
    expectThrowMentioning([&] { triangulatePoints(rig, Mat::zeros(3, 3, CV_64F), X); }, "imagePoints");
    Triangulator::Params badCriteria;
    badCriteria.criteria = TermCriteria(0, 100, 1e-12);
    expectThrowMentioning([&] { Triangulator::create(rig, noArray(), badCriteria); }, "params.criteria.type");
    badCriteria.criteria = TermCriteria(TermCriteria::COUNT, 0, 0);
    expectThrowMentioning([&] { Triangulator::create(rig, noArray(), badCriteria); }, "params.criteria.maxCount");
    badCriteria.criteria = TermCriteria(TermCriteria::EPS, 0, std::numeric_limits<double>::quiet_NaN());
    expectThrowMentioning([&] { Triangulator::create(rig, noArray(), badCriteria); }, "params.criteria.epsilon");
}

TEST(StereoUncertainty_Triangulator, terminationCriteriaAsInCalib3d)
{
    // The default: TermCriteria(COUNT + EPS, 100, 1e-12); a part whose flag is not set takes its default, so
    // COUNT alone and EPS alone (with the default values) give the default's result bit for bit.
    const Triangulator::Params d;
    EXPECT_EQ(TermCriteria::COUNT + TermCriteria::EPS, d.criteria.type);
    EXPECT_EQ(100, d.criteria.maxCount);
    EXPECT_EQ(1e-12, d.criteria.epsilon);
    const Ptr<ImageFormationModel> rig = paperRig();
    std::vector<double> p;
    ASSERT_TRUE(projectAll(*rig, Vec3d(120, -80, 2500), p));
    const double noise[4] = {0.7, -1.1, -0.4, 0.9};  // px: a non-zero residual, so the iterations matter
    for (int i = 0; i < 4; ++i)
        p[i] += noise[i];
    Vec3d x0;
    ASSERT_EQ(STATUS_OK, Triangulator::create(rig)->triangulatePoint(p.data(), x0));
    for (const TermCriteria& tc : {TermCriteria(TermCriteria::COUNT, 100, 0), TermCriteria(TermCriteria::EPS, 0, 1e-12)})
    {
        Triangulator::Params params;
        params.criteria = tc;
        Vec3d x;
        ASSERT_EQ(STATUS_OK, Triangulator::create(rig, noArray(), params)->triangulatePoint(p.data(), x)) << tc.type;
        EXPECT_EQ(x0, x) << tc.type;
    }
    // The criteria are used: a step tolerance of 1 (relative to 1 + |x| = 2500 mm) stops before the optimum.
    Triangulator::Params loose;
    loose.criteria = TermCriteria(TermCriteria::EPS, 0, 1.0);
    Vec3d x;
    Triangulator::create(rig, noArray(), loose)->triangulatePoint(p.data(), x);
    EXPECT_NE(x0, x);
}


// Near a pole of the rational distortion (stereo_calib's first view, r* = 1.165: the true point (17.46, 0, 15) has
// r / r* = 0.9991 there and its pixel lies 43 000 px out) the projection's rounding, |dr_d/dr| ulp(r) fx, is far
// above what the fixed-size solver's noise test assumes: 51 of these 20000 1-px samples (17 at x = 17.44) failed
// as no_convergence, although cv::LMSolver solves every one and its point passes the same acceptance; Monte Carlo
// dropped them. Both solvers must succeed on each, within twice the accepted Gauss-Newton step of each other.
TEST(StereoUncertainty_Triangulator, samplesNearThePoleOfTheRationalModelTriangulate)
{
    const Ptr<PinholeRigModel> rig = su_test::stereoCalibRig();
    Triangulator::Params reference;
    reference.solver = SOLVER_LMSOLVER;
    const Ptr<Triangulator> tri = Triangulator::create(rig), triRef = Triangulator::create(rig, noArray(), reference);
    for (const double X : {17.44, 17.46})
    {
        Vec2d uv[2];
        for (int v = 0; v < 2; ++v)
            ASSERT_EQ(STATUS_OK, rig->projectPoint(v, Vec3d(X, 0, 15), uv[v]));
        RNG rng(5);
        int failed = 0;
        for (int s = 0; s < 20000; ++s)
        {
            double p[4];
            for (int a = 0; a < 4; ++a)
                p[a] = uv[a / 2][a % 2] + rng.gaussian(1.0);
            Vec3d x, xRef;
            ASSERT_EQ(STATUS_OK, triRef->triangulatePoint(p, xRef)) << "x " << X << " sample " << s;
            const int st = tri->triangulatePoint(p, x);
            failed += st != STATUS_OK;
            if (st == STATUS_OK)
            {
                EXPECT_LE(cv::norm(x - xRef), 2e-8 * (1 + cv::norm(xRef))) << "x " << X << " sample " << s;
            }
        }
        EXPECT_EQ(0, failed) << "x " << X;
    }
}

}  // namespace
}  // namespace opencv_test
