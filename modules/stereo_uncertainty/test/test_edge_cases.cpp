// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Numerical edge cases (issue #10): each is either a result or its own status, never a plausible wrong number.
#include "test_precomp.hpp"

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;
using su_test::throwsNaming;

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

// The same for the prism, the measurements, the error budget, design and calibration: a NaN or Inf coordinate of
// a measured point used to give MEASUREMENT_OK with a NaN value, NaN true points a NaN true value, a NaN
// working-volume point an envelope without it, and a NaN board pose "a board point is behind a camera".
TEST(StereoUncertainty_EdgeCases, nanAndInfInTheOtherArrayInputs)
{
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope"), rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    Mat P;
    P.push_back(imagePointsOf(*rig, Vec3d(0, 0, 2000)));
    P.push_back(imagePointsOf(*rig, Vec3d(10, 0, 2000)));
    InputErrors e;
    e.imagePointCov = Mat(1, 1, CV_64F, Scalar(0.25));
    const Ptr<Measurement> length = SegmentLength::create();
    for (const double bad : {kNan, kInf})
    {
        // the prism's point inputs: a status; its parameters and geometry: an exception naming the entry
        Vec2d q;
        Ray ray;
        EXPECT_EQ(STATUS_INVALID_INPUT, endo->projectPoint(0, Vec3d(bad, 0, 40), q));
        EXPECT_EQ(STATUS_INVALID_INPUT, endo->backprojectPoint(1, Vec2d(200, bad), ray));
        Mat pix, st, o, d;
        endo->project(0, Mat((Mat_<double>(1, 3) << 0, bad, 40)), pix, st);
        EXPECT_EQ(STATUS_INVALID_INPUT, st.at<int>(0));
        endo->backproject(1, Mat((Mat_<double>(1, 2) << bad, 40)), o, d, st);
        EXPECT_EQ(STATUS_INVALID_INPUT, st.at<int>(0));
        Mat k;
        endo->getParams(k);
        k.at<double>(2) = bad;
        EXPECT_TRUE(throwsNaming([&] { endo->withParams(k); }, "params[2] (cx) must be finite"));
        PrismModel::Geometry g;
        g.glassIndex = bad;
        EXPECT_TRUE(throwsNaming([&] { PrismModel::create(g); }, "glassIndex must be finite"));
        const Mat K(Matx33d(1000, 0, 320, 0, 1000, 240, 0, 0, 1));
        const std::vector<Mat> Ks = {K, K}, Ds = {Mat::zeros(5, 1, CV_64F), Mat::zeros(5, 1, CV_64F)};
        const std::vector<Mat> rv = {Mat::zeros(3, 1, CV_64F), Mat(Vec3d(0, bad, 0))};
        const std::vector<Mat> tv = {Mat::zeros(3, 1, CV_64F), Mat(Vec3d(-100, 0, 0))};
        EXPECT_TRUE(throwsNaming([&] { PinholeRigModel::createMultiView(Ks, Ds, std::vector<Size>(2), rv, tv); },
                                 "rvecs[1] must be finite"));

        // measurements: the points of evaluate() and the true points of an estimate name themselves
        double r = 0;
        EXPECT_TRUE(throwsNaming([&] { length->evaluate(Mat((Mat_<double>(2, 3) << 0, 0, 1000, bad, 0, 1000)), r); },
                                 "points must be finite, entry (1,0)"));
        Mat Pb = P.clone();
        Pb.at<double>(1, 0) = bad;
        const Ptr<ErrorPropagator> methods[3] = {LinearizationPropagator::create(), UnscentedPropagator::create(),
                                                 MonteCarloPropagator::create()};
        for (const Ptr<ErrorPropagator>& m : methods)
            EXPECT_TRUE(throwsNaming([&] { estimateMeasurementUncertainty(m, tri, length, Pb, e); },
                                     "imagePoints must be finite, entry (1,0)"))
                << m->getDefaultName();
        const Mat truth = (Mat_<double>(2, 3) << 0, 0, 2000, 10, bad, 2000);
        EXPECT_TRUE(throwsNaming([&] { estimateMeasurementUncertainty(methods[0], tri, length, P, e, truth); },
                                 "truePoints must be finite, entry (1,1)"));
        EXPECT_TRUE(throwsNaming([&] { LinearizationPropagator::create()->propagatePoints(tri, P, e, truth); },
                                 "truePoints must be finite, entry (1,1)"));

        // the error budget: a world point that is not finite is a point that is not seen
        EXPECT_EQ(STATUS_INVALID_INPUT, computeErrorBudget(tri, Mat((Mat_<double>(1, 3) << 0, bad, 2000)), e).status);
        EXPECT_EQ(STATUS_INVALID_INPUT, computeErrorBudget(tri, truth, e, length).status);

        // design: variables and working-volume points
        const Ptr<SystemDesign> designs[2] = {RigDesign::create(), EndoscopeDesign::create()};
        const Mat volumes[2] = {(Mat_<double>(2, 3) << 0, 0, 1000, 0, bad, 2000), (Mat_<double>(2, 3) << 0, 0, 30, bad, 0, 40)};
        for (int i = 0; i < 2; ++i)
        {
            const Ptr<SystemDesign>& dsg = designs[i];
            Mat vars(1, (int)dsg->variableNames().size(), CV_64F, Scalar(bad));
            EXPECT_TRUE(throwsNaming([&] { dsg->withVariables(vars); }, "must be finite")) << i;
            EXPECT_TRUE(throwsNaming([&] { dsg->envelopeSize(dsg->createModel(), volumes[i]); }, "worldPoints must be finite"))
                << i;
            EXPECT_TRUE(throwsNaming([&] { evaluateDesign(dsg, volumes[i], DesignCriterion(), e); },
                                     "volumePoints must be finite"))
                << i;
            MonteCarloPropagator::Params mp;
            mp.numSamples = 200;
            EXPECT_TRUE(throwsNaming([&] { checkDesignByMonteCarlo(dsg, volumes[i], DesignCriterion(), e, mp); },
                                     "volumePoints must be finite"))
                << i;
        }

        // calibration: board points, corners and board poses
        std::vector<std::vector<Point3f>> obj(3);
        std::vector<std::vector<Point2f>> img1(3), img2(3);
        for (int v = 0; v < 3; ++v)
            for (int a = 0; a < 6; ++a)
                for (int b = 0; b < 5; ++b)
                {
                    obj[v].push_back(Point3f(a * 10.f, b * 10.f, 0));
                    img1[v].push_back(Point2f(300 + a * 20.f + v, 200 + b * 20.f));
                    img2[v].push_back(Point2f(250 + a * 20.f + v, 200 + b * 20.f));
                }
        Mat K1, D1, K2, D2, R, T;
        std::vector<std::vector<Point2f>> img1b = img1;
        img1b[1][3].x = (float)bad;
        EXPECT_TRUE(throwsNaming([&] { calibrateStereoRig(obj, img1b, img2, K1, D1, K2, D2, Size(640, 480), R, T); },
                                 "imagePoints1[1]: point 3 is not finite"));
        std::vector<std::vector<Point3f>> objb = obj;
        objb[2][4].y = (float)bad;
        EXPECT_TRUE(throwsNaming([&] { calibrateStereoRig(objb, img1, img2, K1, D1, K2, D2, Size(640, 480), R, T); },
                                 "objectPoints[2]: point 4 is not finite"));
        const Ptr<PinholeRigModel> pinhole = rig.dynamicCast<PinholeRigModel>();
        std::vector<Vec3d> rvecs(3), tvecs(3, Vec3d(0, 0, 1000));
        Mat res;
        EXPECT_TRUE(throwsNaming([&] { computeStereoReprojectionResiduals(pinhole, objb, img1, img2, rvecs, tvecs, res); },
                                 "objectPoints[2]: point 4 is not finite"));
        tvecs[1][0] = bad;
        EXPECT_TRUE(throwsNaming([&] { computeStereoReprojectionResiduals(pinhole, obj, img1, img2, rvecs, tvecs, res); },
                                 "tvecs[1] must be finite"));
        tvecs[1][0] = 0;
        rvecs[2][1] = bad;
        EXPECT_TRUE(throwsNaming([&] { computeStereoReprojectionResiduals(pinhole, obj, img1, img2, rvecs, tvecs, res); },
                                 "rvecs[2] must be finite"));
    }
}

}  // namespace
}  // namespace opencv_test
