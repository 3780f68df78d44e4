// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Numerical edge cases (issue #10): each is either a result or its own status, never a plausible wrong number.
#include "test_precomp.hpp"

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

using su_test::imagePointsOf;

// The image is [-0.5, w - 0.5] x [-0.5, h - 0.5] (pixel centres at integers): a point imaged 1e-6 px inside
// the border is ok, 1e-6 px outside is outside_image, with its pixel kept.
TEST(StereoUncertainty_EdgeCases, imageBorderAndJustOutside)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Size s = rig->imageSize(0);
    ASSERT_FALSE(s.empty());
    for (const double offset : {-1e-6, 1e-6})
    {
        const Vec2d border(s.width - 0.5 + offset, 0.5 * s.height);
        Ray ray;
        ASSERT_EQ(STATUS_OK, rig->backprojectPoint(0, border, ray));
        const Vec3d X = ray.c + 2000 * ray.v;
        Mat pixels, status;
        rig->project(0, Mat(X).reshape(1, 1), pixels, status);
        EXPECT_EQ(offset < 0 ? STATUS_OK : STATUS_OUTSIDE_IMAGE, status.at<int>(0)) << offset;
        EXPECT_NEAR(border[0], pixels.at<double>(0, 0), 1e-7) << offset;
    }
}

// Near-parallel rays: ten times the paper rig's working range (z = 30 m). Every method gives its status or a
// finite positive covariance; linearization's sigma_z grows about as z^2 (from 3 m to 30 m by ~100).
TEST(StereoUncertainty_EdgeCases, nearParallelRaysAtTenTimesTheWorkingRange)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    InputErrors e;
    e.imagePointCov = Mat(1, 1, CV_64F, Scalar(1.0));
    const PointUncertainty near = LinearizationPropagator::create()->propagatePoint(tri, imagePointsOf(*rig, Vec3d(0, 0, 3000)), e);
    const PointUncertainty far = LinearizationPropagator::create()->propagatePoint(tri, imagePointsOf(*rig, Vec3d(0, 0, 30000)), e);
    ASSERT_EQ(STATUS_OK, near.status);
    ASSERT_EQ(STATUS_OK, far.status);
    // sigma_z ~ z^2 sigma_p / (f b) only for a fronto-parallel rig (this one's baseline has a 20 mm z part:
    // the ratio is 99.3): a band around 100 that a wrong (say linear in z, ratio 10) growth cannot meet.
    EXPECT_NEAR(100, far.sigma()[2] / near.sigma()[2], 5);
    MonteCarloPropagator::Params mp;
    mp.numSamples = 2000;
    for (const Ptr<ErrorPropagator>& m : {Ptr<ErrorPropagator>(UnscentedPropagator::create()),
                                          Ptr<ErrorPropagator>(MonteCarloPropagator::create(mp))})
    {
        const PointUncertainty u = m->propagatePoint(tri, imagePointsOf(*rig, Vec3d(0, 0, 30000)), e);
        if (u.status == STATUS_OK)
        {
            EXPECT_TRUE(checkRange(Mat(u.covariance)) && u.covariance(2, 2) > 0) << m->getDefaultName();
        }
    }
}

// sigma_p = 100 px: linearization is exactly proportional to sigma_p (x100 in sigma); the unscented
// transform and Monte Carlo give a status or finite numbers (points then land far off: some draws fail).
TEST(StereoUncertainty_EdgeCases, sigmaP100px)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat p = imagePointsOf(*rig, Vec3d(0, 0, 2000));
    InputErrors one, hundred;
    one.imagePointCov = Mat(1, 1, CV_64F, Scalar(1.0));
    hundred.imagePointCov = Mat(1, 1, CV_64F, Scalar(1e4));
    const Ptr<ErrorPropagator> lin = LinearizationPropagator::create();
    const Vec3d s1 = lin->propagatePoint(tri, p, one).sigma(), s100 = lin->propagatePoint(tri, p, hundred).sigma();
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(100, s100[a] / s1[a], 1e-9);
    MonteCarloPropagator::Params mp;
    mp.numSamples = 2000;
    for (const Ptr<ErrorPropagator>& m : {Ptr<ErrorPropagator>(UnscentedPropagator::create()),
                                          Ptr<ErrorPropagator>(MonteCarloPropagator::create(mp))})
    {
        const PointUncertainty u = m->propagatePoint(tri, p, hundred);
        if (u.status == STATUS_OK)
        {
            EXPECT_TRUE(checkRange(Mat(u.covariance)) && checkRange(Mat(u.mean))) << m->getDefaultName();
        }
    }
}

// Sigma_p singular (a zero variance: the triangulation whitens with Sigma_p^-1/2) is a contract violation;
// Sigma_k with fixed parameters (zero rows and columns) is valid and equals leaving them out.
TEST(StereoUncertainty_EdgeCases, singularImageCovAndFixedCalibrationParameters)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat p = imagePointsOf(*rig, Vec3d(50, 0, 2000));
    InputErrors e;
    e.imagePointCov = Mat::diag((Mat_<double>(4, 1) << 1, 1, 0, 1));
    try
    {
        LinearizationPropagator::create()->propagatePoint(tri, p, e);
        ADD_FAILURE() << "no exception for a singular errors.imagePointCov";
    }
    catch (const cv::Exception& ex)
    {
        EXPECT_NE(std::string::npos, ex.err.find("errors.imagePointCov must be positive definite")) << ex.err;
    }
    EXPECT_THROW(Triangulator::create(rig, e.imagePointCov), cv::Exception);
    e.imagePointCov = Mat();
    const Mat full = su_test::rigCalibrationCov(*rig);  // view 0's pose and most distortion terms fixed (zero)
    e.paramCov = full;
    const PointUncertainty u = LinearizationPropagator::create()->propagatePoint(tri, p, e);
    ASSERT_EQ(STATUS_OK, u.status);
    EXPECT_GT(u.covariance(2, 2), LinearizationPropagator::create()->propagatePoint(tri, p, InputErrors()).covariance(2, 2));
}

// NaN and Inf in every array input of the public functions: a status for a point input, a cv::Exception
// naming the argument for everything else.
TEST(StereoUncertainty_EdgeCases, nanAndInfInEveryArrayInput)
{
    const Ptr<PinholeRigModel> rig = builtinModel("paper-rig").dynamicCast<PinholeRigModel>();
    const Mat K = rig->cameraMatrix(0), D = rig->distCoeffs(0), K1 = rig->cameraMatrix(1), D1 = rig->distCoeffs(1);
    Mat R, T;
    rig->getPose(1, R, T);
    const Mat good = imagePointsOf(*rig, Vec3d(0, 0, 2000));
    for (const double bad : {kNan, kInf})
    {
        // point inputs: a status
        Vec2d q;
        Ray ray;
        EXPECT_EQ(STATUS_INVALID_INPUT, rig->projectPoint(0, Vec3d(bad, 0, 1000), q));
        EXPECT_EQ(STATUS_INVALID_INPUT, rig->backprojectPoint(0, Vec2d(100, bad), ray));
        Mat pts = good.clone();
        pts.at<double>(0, 1) = bad;
        Mat X, S;
        triangulatePoints(rig, pts, X, S);
        EXPECT_EQ(STATUS_INVALID_INPUT, S.at<int>(0));
        std::vector<Point2d> p1 = {Point2d(good.at<double>(0), bad)}, p2 = {Point2d(good.at<double>(2), good.at<double>(3))};
        triangulateStereoPoints(K, D, K1, D1, R, T, p1, p2, X, S);
        EXPECT_EQ(STATUS_INVALID_INPUT, S.at<int>(0));
        Mat C;
        estimateStereoPointUncertainty(K, D, K1, D1, R, T, p1, p2, Mat(1, 1, CV_64F, Scalar(1.0)), noArray(), X, C, S);
        EXPECT_EQ(STATUS_INVALID_INPUT, S.at<int>(0));
        Mat pix, st;
        rig->project(0, Mat((Mat_<double>(1, 3) << 0, bad, 1000)), pix, st);
        EXPECT_EQ(STATUS_INVALID_INPUT, st.at<int>(0));
        // everything else: an exception naming the argument
        Mat Kb = K.clone(), Db = D.clone(), Tb = T.clone();
        Kb.at<double>(0, 0) = bad;
        Db.at<double>(0) = bad;
        Tb.at<double>(0) = bad;
        EXPECT_THROW(PinholeRigModel::create(Kb, D, K1, D1, Size(), R, T), cv::Exception);
        EXPECT_THROW(PinholeRigModel::create(K, Db, K1, D1, Size(), R, T), cv::Exception);
        EXPECT_THROW(PinholeRigModel::create(K, D, K1, D1, Size(), R, Tb), cv::Exception);
        Mat k;
        rig->getParams(k);
        k.at<double>(0) = bad;
        EXPECT_THROW(rig->withParams(k), cv::Exception);
        InputErrors e;
        e.imagePointCov = Mat(1, 1, CV_64F, Scalar(bad));
        EXPECT_THROW(LinearizationPropagator::create()->propagatePoint(Triangulator::create(rig), good, e), cv::Exception);
        EXPECT_THROW(Triangulator::create(rig, e.imagePointCov), cv::Exception);
        e = InputErrors();
        e.imagePointBias = (Mat_<double>(4, 1) << 0, bad, 0, 0);
        EXPECT_THROW(LinearizationPropagator::create()->propagatePoint(Triangulator::create(rig), good, e), cv::Exception);
        e = InputErrors();
        e.paramBias = Mat::zeros(rig->numParams(), 1, CV_64F);
        e.paramBias.at<double>(3) = bad;
        EXPECT_THROW(LinearizationPropagator::create()->propagatePoint(Triangulator::create(rig), good, e), cv::Exception);
        EXPECT_THROW(LinearizationPropagator::create()->propagatePoint(Triangulator::create(rig), pts, InputErrors()),
                     cv::Exception);
        EXPECT_THROW(LinearizationPropagator::create()->propagatePoint(Triangulator::create(rig), good, InputErrors(),
                                                                        Mat((Mat_<double>(1, 3) << 0, 0, bad))),
                     cv::Exception);
    }
}

}  // namespace
}  // namespace opencv_test
