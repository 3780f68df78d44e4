// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// calibrateStereoRig(): its Jacobian against central differences, its optimum against cv::stereoCalibrate, its
// analytic covariance against a Monte Carlo re-calibration, its jackknife against the analytic form, and
// detectChessboardCorners() on a rendered board.
#include "test_precomp.hpp"

#include <numeric>

#include "opencv2/imgproc.hpp"

namespace opencv_test {
namespace {

namespace su = cv::stereo_uncertainty;

/** A rig like the one of OpenCV's stereo sample images (640x480, f ~ 530 px, barrel distortion, a baseline of
about 3.3 squares along x), boards of 6x5 corners (unit: one square) seen by both cameras. */
struct SyntheticRig
{
    cv::Ptr<su::PinholeRigModel> rig;
    cv::Size imageSize{640, 480};
    std::vector<std::vector<cv::Point3f>> objectPoints;
    std::vector<cv::Vec3d> rvecs, tvecs;  // board poses in camera 1

    SyntheticRig(int numViews, uint64 seed, int cols = 6, int rows = 5)
    {
        const cv::Matx33d K1(532, 0, 332, 0, 531, 233, 0, 0, 1), K2(537, 0, 326, 0, 536, 249, 0, 0, 1);
        const cv::Matx<double, 1, 5> D1(-0.28, 0.10, 0.001, -0.0005, 0), D2(-0.27, 0.08, -0.0008, 0.0004, 0);
        const cv::Vec3d rvec(0.005, -0.008, 0.003), T(-3.33, 0.04, 0.01);
        rig = su::PinholeRigModel::create(K1, D1, K2, D2, imageSize, rvec, T);
        std::vector<cv::Point3f> board;
        for (int y = 0; y < rows; ++y)
            for (int x = 0; x < cols; ++x)
                board.emplace_back((float)x, (float)y, 0.f);
        cv::RNG rng(seed);
        while ((int)rvecs.size() < numViews)
        {
            // Draws in sequence (last component first, the order g++ evaluated the former constructor
            // arguments in): the same boards with every compiler; an unsequenced order gave clang other data.
            const double rz = rng.uniform(-0.3, 0.3), ry = rng.uniform(-0.6, 0.6), rx = rng.uniform(-0.6, 0.6);
            const cv::Vec3d rv(rx, ry, rz);
            cv::Matx33d Rb;
            cv::Rodrigues(rv, Rb);
            const double cz = rng.uniform(9.0, 15.0), cy = rng.uniform(-1.5, 1.5), cx = rng.uniform(-2.0, 2.0);
            const cv::Vec3d centre(cx, cy, cz);
            const cv::Vec3d tv = centre - Rb * cv::Vec3d((cols - 1) / 2., (rows - 1) / 2., 0);
            bool ok = true;
            for (const cv::Point3f& p : board)
                for (int cam = 0; cam < 2 && ok; ++cam)
                {
                    cv::Vec2d q;
                    ok = rig->projectPoint(cam, Rb * cv::Vec3d(p.x, p.y, p.z) + tv, q) == su::STATUS_OK &&
                         q[0] > 20 && q[0] < imageSize.width - 20 && q[1] > 20 && q[1] < imageSize.height - 20;
                }
            if (!ok)
                continue;
            rvecs.push_back(rv);
            tvecs.push_back(tv);
            objectPoints.push_back(board);
        }
    }

    //! The corners of every view in camera `cam`, plus i.i.d. N(0, sigma^2) noise per coordinate.
    std::vector<std::vector<cv::Point2f>> render(int cam, double sigma, cv::RNG& rng) const
    {
        std::vector<std::vector<cv::Point2f>> out(objectPoints.size());
        for (size_t v = 0; v < objectPoints.size(); ++v)
        {
            cv::Matx33d Rb;
            cv::Rodrigues(rvecs[v], Rb);
            for (const cv::Point3f& p : objectPoints[v])
            {
                cv::Vec2d q;
                CV_Assert(rig->projectPoint(cam, Rb * cv::Vec3d(p.x, p.y, p.z) + tvecs[v], q) == su::STATUS_OK);
                const double ny = rng.gaussian(sigma), nx = rng.gaussian(sigma);  // in sequence, as above
                out[v].emplace_back((float)(q[0] + nx), (float)(q[1] + ny));
            }
        }
        return out;
    }
};

//! The entries of k a calibration estimated: those with a non-zero variance in Sigma_k.
std::vector<int> freeEntries(const cv::Mat& cov)
{
    std::vector<int> idx;
    for (int i = 0; i < cov.rows; ++i)
        if (cov.at<double>(i, i) > 0)
            idx.push_back(i);
    return idx;
}

/** Wilson-Hilferty approximation of the quantile of chi^2 with k degrees of freedom at the standard normal
quantile z (accurate to ~1% of the quantile for k >= 10, far finer than the bounds it makes here). */
double chi2Quantile(double k, double z)
{
    const double a = 2. / (9. * k);
    return k * std::pow(1. - a + z * std::sqrt(a), 3);
}

TEST(StereoUncertainty_Calibration, residualJacobianMatchesCentralDifferences)
{
    const SyntheticRig s(3, 11);
    cv::RNG rng(5);
    const auto img1 = s.render(0, 0.3, rng), img2 = s.render(1, 0.3, rng);
    // A rig with every distortion term (14 coefficients) so that each column of the Jacobian is exercised.
    cv::Mat D(1, 14, CV_64F, cv::Scalar(0));
    D.at<double>(0) = -0.28; D.at<double>(1) = 0.1; D.at<double>(2) = 1e-3; D.at<double>(3) = -5e-4;
    D.at<double>(4) = 0.01; D.at<double>(5) = 0.02; D.at<double>(6) = -0.01; D.at<double>(7) = 0.005;
    D.at<double>(8) = 1e-3; D.at<double>(9) = -1e-3; D.at<double>(10) = 2e-3; D.at<double>(11) = 1e-3;
    D.at<double>(12) = 0.01; D.at<double>(13) = -0.02;
    cv::Mat R2, t2;
    s.rig->getPose(1, R2, t2);
    const cv::Ptr<su::PinholeRigModel> rig =
        su::PinholeRigModel::create(s.rig->cameraMatrix(0), D, s.rig->cameraMatrix(1), D, s.imageSize, R2, t2);
    cv::Mat k;
    rig->getParams(k);
    const int np = k.rows, N = (int)s.rvecs.size();
    cv::Mat x(np + 6 * N, 1, CV_64F);
    k.copyTo(x.rowRange(0, np));
    for (int v = 0; v < N; ++v)
        for (int j = 0; j < 3; ++j)
        {
            x.at<double>(np + 6 * v + j) = s.rvecs[v][j];
            x.at<double>(np + 6 * v + 3 + j) = s.tvecs[v][j];
        }
    const auto f = [&](const cv::Mat& p, cv::Mat& y) {
        std::vector<cv::Vec3d> rv(N), tv(N);
        for (int v = 0; v < N; ++v)
            for (int j = 0; j < 3; ++j)
            {
                rv[v][j] = p.at<double>(np + 6 * v + j);
                tv[v][j] = p.at<double>(np + 6 * v + 3 + j);
            }
        const cv::Ptr<su::PinholeRigModel> m = rig->withParams(p.rowRange(0, np)).dynamicCast<su::PinholeRigModel>();
        su::computeStereoReprojectionResiduals(m, s.objectPoints, img1, img2, rv, tv, y);
        return true;
    };
    cv::Mat r, J;
    su::computeStereoReprojectionResiduals(rig, s.objectPoints, img1, img2, s.rvecs, s.tvecs, r, J);
    ASSERT_EQ(r.rows, 4 * 30 * N);
    ASSERT_EQ(J.cols, np + 6 * N);
    // Central differences with step 1e-6 (relative) have a truncation error ~1e-12 and a rounding error
    // ~1e-16 * |r| / 1e-6 ~ 1e-8 px here: 1e-6 of the row's largest entry is far above both.
    EXPECT_TRUE(su_test::jacobianNear(J, su_test::numericJacobian(f, x), 1e-6, 1e-7));
}

/** cv::stereoCalibrate at its optimum (tight criteria) versus calibrateStereoRig started elsewhere. With
CALIB_SAME_FOCAL_LENGTH OpenCV does not reach the minimum (see calibrateStereoRig): ours must then be lower. */
void expectEqualsStereoCalibrate(int flags)
{
    const SyntheticRig s(10, 21);
    cv::RNG rng(7);
    const auto img1 = s.render(0, 0.3, rng), img2 = s.render(1, 0.3, rng);
    cv::Mat K1 = s.rig->cameraMatrix(0), K2 = s.rig->cameraMatrix(1), D1 = s.rig->distCoeffs(0), D2 = s.rig->distCoeffs(1);
    if (flags & cv::CALIB_RATIONAL_MODEL)
    {
        cv::Mat z = cv::Mat::zeros(1, 3, CV_64F);
        cv::hconcat(D1, z, D1);
        cv::hconcat(D2, z, D2);
    }
    if (flags & cv::CALIB_SAME_FOCAL_LENGTH)
        K2(cv::Rect(0, 0, 2, 2)) = K1(cv::Rect(0, 0, 2, 2)) * 1.0;
    if (flags & cv::CALIB_ZERO_TANGENT_DIST)
        for (cv::Mat* D : {&D1, &D2})
            D->at<double>(2) = D->at<double>(3) = 0;
    cv::Mat Rcv, Tcv;
    cv::Mat K1cv = K1.clone(), K2cv = K2.clone(), D1cv = D1.clone(), D2cv = D2.clone();
    const double rmsCv = cv::stereoCalibrate(
        s.objectPoints, img1, img2, K1cv, D1cv, K2cv, D2cv, s.imageSize, Rcv, Tcv, cv::noArray(), cv::noArray(),
        flags | cv::CALIB_USE_INTRINSIC_GUESS,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 1000, DBL_EPSILON));

    // OpenCV may return more coefficients than it was given (14 with CALIB_RATIONAL_MODEL): the extra ones are
    // zero and fixed; compare the coefficients of the model both estimated.
    for (cv::Mat* Dcv : {&D1cv, &D2cv})
    {
        *Dcv = Dcv->reshape(1, 1);
        ASSERT_GE(Dcv->cols, D1.cols);
        if (Dcv->cols > D1.cols)
        {
            EXPECT_EQ(cv::norm(Dcv->colRange(D1.cols, Dcv->cols), cv::NORM_INF), 0.);
            *Dcv = Dcv->colRange(0, D1.cols).clone();
        }
    }

    // Our bundle adjustment from a start 1% off in the focal lengths and 0.05 squares off in T.
    cv::Mat K1s = K1.clone(), K2s = K2.clone(), D1s = D1.clone(), D2s = D2.clone();
    K1s(cv::Rect(0, 0, 2, 2)) *= 1.01;
    K2s(cv::Rect(0, 0, 2, 2)) *= 1.01;
    cv::Mat Rs, Ts;
    s.rig->getPose(1, Rs, Ts);
    Ts += cv::Mat(cv::Vec3d(0.05, -0.05, 0.05));
    const su::StereoRigCalibration c = su::calibrateStereoRig(
        s.objectPoints, img1, img2, K1s, D1s, K2s, D2s, s.imageSize, Rs, Ts,
        flags | cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_USE_EXTRINSIC_GUESS,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12), su::CALIB_COVARIANCE_ANALYTIC, 0);

    if (flags & cv::CALIB_SAME_FOCAL_LENGTH)
    {
        EXPECT_LT(c.rms, rmsCv);
        return;
    }
    // The same minimum of the same cost: the RMS to 1e-9 relative, every parameter to 1e-3 of its standard
    // deviation (a difference of that size is invisible in any use of the calibration).
    EXPECT_NEAR(c.rms, rmsCv, 1e-9 * rmsCv);
    const cv::Ptr<su::PinholeRigModel> cvRig = su::PinholeRigModel::create(K1cv, D1cv, K2cv, D2cv, s.imageSize, Rcv, Tcv);
    cv::Mat kCv, kOurs;
    cvRig->getParams(kCv);
    c.rig->getParams(kOurs);
    const std::vector<cv::String> names = c.rig->paramNames();
    const std::vector<int> est = freeEntries(c.paramCovariance);
    EXPECT_GE(est.size(), 14u);
    for (int i : est)
        EXPECT_NEAR(kOurs.at<double>(i), kCv.at<double>(i), 1e-3 * std::sqrt(c.paramCovariance.at<double>(i, i)))
            << names[i];
    // What the flags fix stays fixed (zero variance) and what they tie is tied.
    for (int i = 0; i < kOurs.rows; ++i)
    {
        if (c.paramCovariance.at<double>(i, i) == 0)
        {
            EXPECT_NEAR(kOurs.at<double>(i), kCv.at<double>(i), 1e-12 * (1 + std::abs(kCv.at<double>(i)))) << names[i];
        }
    }
}

TEST(StereoUncertainty_Calibration, bundleAdjustmentEqualsStereoCalibrateDefaultFlags)
{
    expectEqualsStereoCalibrate(0);
}

TEST(StereoUncertainty_Calibration, bundleAdjustmentEqualsStereoCalibrateStereoCalibSampleFlags)
{
    // The flags of OpenCV's samples/cpp/stereo_calib.cpp (less CALIB_USE_INTRINSIC_GUESS, added by the test, and
    // CALIB_SAME_FOCAL_LENGTH, below): fixed and tied parameters (aspect ratio), a rational model with only k6.
    expectEqualsStereoCalibrate(cv::CALIB_FIX_ASPECT_RATIO | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_RATIONAL_MODEL |
                                cv::CALIB_FIX_K3 | cv::CALIB_FIX_K4 | cv::CALIB_FIX_K5);
}

TEST(StereoUncertainty_Calibration, bundleAdjustmentBelowStereoCalibrateWithSameFocalLength)
{
    expectEqualsStereoCalibrate(cv::CALIB_FIX_ASPECT_RATIO | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_SAME_FOCAL_LENGTH |
                                cv::CALIB_RATIONAL_MODEL | cv::CALIB_FIX_K3 | cv::CALIB_FIX_K4 | cv::CALIB_FIX_K5);
}

TEST(StereoUncertainty_Calibration, analyticCovarianceMatchesMonteCarloRecalibration)
{
    const SyntheticRig s(8, 31);
    const double sigma = 0.3;
    const int numTrials = 200;
    cv::Mat kTrue;
    s.rig->getParams(kTrue);
    const int np = kTrue.rows;
    cv::Mat estimates(numTrials, np, CV_64F), covSum = cv::Mat::zeros(np, np, CV_64F);
    std::vector<cv::Mat> covs(numTrials);
    cv::parallel_for_(cv::Range(0, numTrials), [&](const cv::Range& range) {
        for (int t = range.start; t < range.end; ++t)
        {
            cv::RNG rng(1000 + t);  // one seed per trial: independent of the thread count
            const auto img1 = s.render(0, sigma, rng), img2 = s.render(1, sigma, rng);
            cv::Mat K1 = s.rig->cameraMatrix(0), K2 = s.rig->cameraMatrix(1), D1 = s.rig->distCoeffs(0),
                    D2 = s.rig->distCoeffs(1), R, T;
            s.rig->getPose(1, R, T);
            const su::StereoRigCalibration c = su::calibrateStereoRig(
                s.objectPoints, img1, img2, K1, D1, K2, D2, s.imageSize, R, T,
                cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_USE_EXTRINSIC_GUESS,
                cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-10),
                su::CALIB_COVARIANCE_ANALYTIC, 0);
            cv::Mat k;
            c.rig->getParams(k);
            cv::Mat(k.t()).copyTo(estimates.row(t));
            covs[t] = c.paramCovariance;
        }
    });
    for (const cv::Mat& c : covs)
        covSum += c;
    const cv::Mat analytic = covSum / numTrials;  // E[s^2] = sigma^2: the mean removes the noise of one s^2
    const std::vector<int> est = freeEntries(analytic);
    ASSERT_EQ(est.size(), 2u * 9 + 6);  // fx fy cx cy k1 k2 p1 p2 k3 per camera, R and T
    cv::Mat mean;
    cv::reduce(estimates, mean, 0, cv::REDUCE_AVG);
    const std::vector<cv::String> names = s.rig->paramNames();
    // Variance of each parameter: a sample variance of N draws has relative standard error sqrt(2/(N-1)).
    const double kVarianceTol = 4 * std::sqrt(2. / (numTrials - 1));
    const int p = (int)est.size();
    cv::Mat Sa(p, p, CV_64F), dev(numTrials, p, CV_64F);
    for (int a = 0; a < p; ++a)
    {
        for (int b = 0; b < p; ++b)
            Sa.at<double>(a, b) = analytic.at<double>(est[a], est[b]);
        for (int t = 0; t < numTrials; ++t)
            dev.at<double>(t, a) = estimates.at<double>(t, est[a]) - kTrue.at<double>(est[a]);
        const cv::Mat col = dev.col(a) - mean.at<double>(est[a]) + kTrue.at<double>(est[a]);
        const double mcVar = col.dot(col) / (numTrials - 1);
        EXPECT_NEAR(mcVar / Sa.at<double>(a, a), 1., kVarianceTol) << names[est[a]];
        // The estimate is unbiased to first order: its mean is within 4 standard errors of the truth.
        EXPECT_NEAR(mean.at<double>(est[a]), kTrue.at<double>(est[a]), 4 * std::sqrt(Sa.at<double>(a, a) / numTrials))
            << names[est[a]];
    }
    // The whole matrix, correlations included: E[(k^ - k)^T Sigma^-1 (k^ - k)] = p; the mean over N trials of a
    // chi^2_p variable has standard error sqrt(2p/N).
    const cv::Mat Si = Sa.inv(cv::DECOMP_CHOLESKY);
    double m2 = 0;
    for (int t = 0; t < numTrials; ++t)
        m2 += cv::Mat(dev.row(t) * Si * dev.row(t).t()).at<double>(0) / numTrials;
    EXPECT_NEAR(m2, p, 4 * std::sqrt(2. * p / numTrials));
}

TEST(StereoUncertainty_Calibration, jackknifeMatchesAnalyticOnModelExactData)
{
    const int numViews = 16;
    const SyntheticRig s(numViews, 41);
    cv::RNG rng(9);
    const auto img1 = s.render(0, 0.3, rng), img2 = s.render(1, 0.3, rng);
    cv::Mat K1, K2, D1, D2, R, T;
    const su::StereoRigCalibration c = su::calibrateStereoRig(s.objectPoints, img1, img2, K1, D1, K2, D2, s.imageSize,
                                                              R, T, 0, cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-10),
                                                              su::CALIB_COVARIANCE_JACKKNIFE);
    ASSERT_EQ(c.covarianceMethod, su::CALIB_COVARIANCE_JACKKNIFE);
    EXPECT_EQ(cv::norm(c.paramCovariance, c.paramCovarianceJackknife, cv::NORM_INF), 0.);
    const std::vector<int> est = freeEntries(c.paramCovarianceAnalytic);
    ASSERT_EQ(est, freeEntries(c.paramCovarianceJackknife));
    // The jackknife variance of one parameter is distributed about like Var * chi^2_{n-1} / (n-1) (n views):
    // both bounds at the normal quantile 4 of that distribution.
    const double lo = chi2Quantile(numViews - 1, -4) / (numViews - 1), hi = chi2Quantile(numViews - 1, 4) / (numViews - 1);
    const std::vector<cv::String> names = c.rig->paramNames();
    double sumLog = 0;
    for (int i : est)
    {
        const double ratio = c.paramCovarianceJackknife.at<double>(i, i) / c.paramCovarianceAnalytic.at<double>(i, i);
        EXPECT_GT(ratio, lo) << names[i];
        EXPECT_LT(ratio, hi) << names[i];
        sumLog += std::log(ratio);
    }
    std::cout << "jackknife / analytic sigma, geometric mean over " << est.size() << " parameters: "
              << std::exp(0.5 * sumLog / est.size()) << std::endl;
}

TEST(StereoUncertainty_Calibration, sigmaPIsUnbiasedOnModelExactData)
{
    const SyntheticRig s(12, 51);
    const double sigma = 0.2;
    cv::RNG rng(3);
    const auto img1 = s.render(0, sigma, rng), img2 = s.render(1, sigma, rng);
    cv::Mat K1, K2, D1, D2, R, T;
    const su::StereoRigCalibration c = su::calibrateStereoRig(s.objectPoints, img1, img2, K1, D1, K2, D2, s.imageSize, R, T);
    // sigma_p^2 * 2 dof / sigma^2 is chi^2 with 2 dof degrees of freedom (for a linear model): its relative
    // standard error is sqrt(1 / (2 dof)) for sigma^2, half that for sigma_p.
    EXPECT_NEAR(c.imagePointSigma / sigma, 1., 4 * 0.5 * std::sqrt(1. / (2 * c.imagePointSigmaDof)));
    EXPECT_NEAR(c.residualSigma / sigma, 1., 4 * 0.5 * std::sqrt(2. / c.degreesOfFreedom));
    EXPECT_GT(c.imagePointSigmaDof, 0.9 * 2 * 30 * 12);
    // Independent noise in the two images: their residuals are uncorrelated (standard error 1/sqrt(2 * corners)).
    EXPECT_NEAR(c.leftRightCorrelation, 0., 4 / std::sqrt(2. * 30 * 12));
    EXPECT_EQ(c.covarianceMethod, su::CALIB_COVARIANCE_JACKKNIFE);  // AUTO with >= 8 views
    EXPECT_EQ(c.perViewErrors.rows, 12);
    EXPECT_EQ(std::accumulate(c.suspect.begin(), c.suspect.end(), 0), 0);
    EXPECT_EQ(c.opencvStdDeviationsIntrinsics.size(), cv::Size(18, 2));
}

TEST(StereoUncertainty_Calibration, outlierAndSuspectViewAreReported)
{
    const SyntheticRig s(10, 61);
    cv::RNG rng(4);
    auto img1 = s.render(0, 0.2, rng), img2 = s.render(1, 0.2, rng);
    img1[2][7].x += 5.f;                      // one bad corner (25 sigma)
    // Camera 2 of view 5 saw the board a moment later, moved across the epipolar lines (a move along them is
    // mostly absorbed by the board's depth).
    for (cv::Point2f& p : img2[5])
        p += cv::Point2f(0.f, 0.8f);
    cv::Mat K1, K2, D1, D2, R, T;
    const su::StereoRigCalibration c = su::calibrateStereoRig(s.objectPoints, img1, img2, K1, D1, K2, D2, s.imageSize, R, T);
    EXPECT_EQ(c.outlierMask.at<uchar>(2, 7), 1);
    EXPECT_GE(c.numOutliers[2], 1);
    for (int v = 0; v < 10; ++v)
        EXPECT_EQ(c.suspect[v], v == 5 ? 1 : 0) << "view " << v << " pose-fit RMS " << c.poseFitRms.at<double>(v);
}

TEST(StereoUncertainty_Calibration, badArguments)
{
    const SyntheticRig s(3, 71);
    cv::RNG rng(1);
    const auto img1 = s.render(0, 0.2, rng), img2 = s.render(1, 0.2, rng);
    cv::Mat K1, K2, D1, D2, R, T;
    const auto expectThrow = [&](const std::function<void()>& f, const std::string& what) {
        try
        {
            f();
            ADD_FAILURE() << "no exception, expected one naming " << what;
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(e.err.find(what), std::string::npos) << e.err;
        }
    };
    auto two = s.objectPoints;
    two.pop_back();
    auto img1two = img1, img2two = img2;
    img1two.pop_back();
    img2two.pop_back();
    expectThrow([&] { su::calibrateStereoRig(two, img1two, img2two, K1, D1, K2, D2, s.imageSize, R, T); }, "at least 3 views");
    expectThrow([&] { su::calibrateStereoRig(s.objectPoints, img1two, img2, K1, D1, K2, D2, s.imageSize, R, T); }, "imagePoints1");
    auto short2 = img2;
    short2[1].pop_back();
    expectThrow([&] { su::calibrateStereoRig(s.objectPoints, img1, short2, K1, D1, K2, D2, s.imageSize, R, T); }, "view 1");
    expectThrow([&] { su::calibrateStereoRig(s.objectPoints, img1, img2, K1, D1, K2, D2, s.imageSize, R, T, cv::CALIB_FIX_K1 << 20); }, "flags");
    expectThrow([&] { su::calibrateStereoRig(s.objectPoints, img1, img2, K1, D1, K2, D2, cv::Size(), R, T); }, "imageSize");
    expectThrow([&] { su::calibrateStereoRig(s.objectPoints, img1, img2, K1, D1, K2, D2, s.imageSize, R, T, cv::CALIB_USE_INTRINSIC_GUESS); }, "cameraMatrix1");
}

TEST(StereoUncertainty_Calibration, chessboardCornersOnARenderedBoard)
{
    // A 9x6 board of 14 px squares rendered 8x supersampled, offset by (3, 5) big pixels (3/8 and 5/8 px: the
    // corners fall between pixel centres), shrunk with area averaging.
    const int sq = 14 * 8, cols = 10, rows = 7, margin = 2 * sq, dx = 3, dy = 5;
    cv::Mat big(rows * sq + 2 * margin, cols * sq + 2 * margin, CV_8U, cv::Scalar(230));
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x)
            if ((x + y) % 2 == 0)
                cv::rectangle(big, cv::Rect(margin + dx + x * sq, margin + dy + y * sq, sq, sq), cv::Scalar(25), cv::FILLED);
    // The optics' blur (a Gaussian of 1.25 px): without it, the area-sampled step edges give cornerSubPix a
    // "pixel locking" bias of 0.07 px that real images do not have (measured; 0.008 px with the blur).
    cv::GaussianBlur(big, big, cv::Size(0, 0), 10.0);
    cv::Mat img;
    cv::resize(big, img, cv::Size(), 1. / 8, 1. / 8, cv::INTER_AREA);
    std::vector<cv::Point2f> corners;
    ASSERT_TRUE(su::detectChessboardCorners(img, cv::Size(9, 6), corners));
    ASSERT_EQ(corners.size(), 54u);
    // Truth: the inner corner at big-image coordinate margin + d + (x+1) sq - 0.5 (between two big pixels); the
    // centre of big pixel i is at (i + 0.5) / 8 - 0.5 in the small image.
    double errFwd = 0, errRev = 0;
    for (int i = 0; i < 54; ++i)
    {
        const auto truth = [&](int j) {
            return cv::Point2d((margin + dx + (j % 9 + 1) * sq - 0.5 + 0.5) / 8 - 0.5,
                               (margin + dy + (j / 9 + 1) * sq - 0.5 + 0.5) / 8 - 0.5);
        };
        // findChessboardCorners may number the board from either end: compare in the order that matches.
        errFwd = std::max(errFwd, cv::norm(cv::Point2d(corners[i]) - truth(i)));
        errRev = std::max(errRev, cv::norm(cv::Point2d(corners[i]) - truth(53 - i)));
    }
    // Sub-pixel corners of a clean board are good to about 1e-3 px; 0.02 px leaves room for the refinement's
    // stopping rule (1e-3 px per step, 40 steps) and is far below a pixel-level detection.
    EXPECT_LT(std::min(errFwd, errRev), 0.02);
    cv::Mat blank(100, 100, CV_8U, cv::Scalar(128));
    EXPECT_FALSE(su::detectChessboardCorners(blank, cv::Size(9, 6), corners));
    EXPECT_TRUE(corners.empty());
}

}  // namespace
}  // namespace opencv_test
