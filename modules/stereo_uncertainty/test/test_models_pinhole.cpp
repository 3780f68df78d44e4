// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// PinholeRigModel: the forward map against cv::projectPoints (pixels and its Jacobian), every analytic Jacobian
// against central differences, the inverse map against the forward map and cv::undistortPoints, the failure
// statuses, the module's file format, and every rejected input.
#include "test_precomp.hpp"

#include <cstdio>
#include <functional>

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;
using su_test::throwsNaming;

// ---- tolerances ------------------------------------------------------------------------------------------

// projectPoint() and cv::projectPoints evaluate the same formula in the same order: the pixels (~1e3 px, ulp
// 1.1e-13) differ by rounding only (observed: bit-identical). 1e-9 px is the requirement.
const double kProjectTolPx = 1e-9;
// Our Jacobian and projectPoints' are two analytic evaluations of the same derivatives: rounding only, a few
// ulps of the largest entry of the row (observed 6e-16 of it). Relative to that entry.
const double kAnalyticJacobianRelTol = 1e-12;
// Central differences with the relative step h = 1e-6 of su_test::numericJacobian: truncation h^2 |f'''| / 6
// and rounding ~eps |f| / h. With pixels ~1e3 px, |f| / |f'| ~ 1..1e3 and the undistortion converged to
// ~1e-15 (normalized units), both stay below ~1e-8 of the row's largest entry (observed at most 3e-9);
// 1e-7 leaves a margin of 30.
const double kFdRelTol = 1e-7;
// The requirement on backproject -> project inside the image (observed 1.4e-11 px: the undistortion
// stops at a residual of 1e-11 px).
const double kRoundTripTolPx = 1e-9;
// cv::undistortPoints with TermCriteria(COUNT + EPS, 1000, 1e-12) stops once its reprojection error is below
// 1e-12 px, our Newton iteration at 1e-11 px: the two undistorted points, expressed in pixels (times fx), may
// differ by the sum of the two residuals over the local magnification of the distortion (~1) plus the
// rounding of the pixels (~1e-13 px); observed 1.3e-11 px. 1e-10 px bounds that with a margin.
const double kUndistortPointsTolPx = 1e-10;
// A rotation given as a matrix is stored as its rotation vector (cv::Rodrigues) and written back as a matrix:
// reading the file converts it once more. Each conversion rounds at a few ulps of 1.
const double kRodriguesRoundTripTol = 1e-14;

// ---- rigs ------------------------------------------------------------------------------------------------

struct ViewSpec
{
    Matx33d A;   // camera matrix, px
    Mat D;       // 1 x n distortion, or empty
    Size size;   // px
    Vec3d rvec;  // world -> view
    Vec3d tvec;  // mm
};

/** Realistic random distortion with n coefficients: every term below ~10% of r at the image corner
(r ~ 0.67 for f = 1500 px on 1600x1200), so that the distortion is monotonic over the image. */
Mat randomDistortion(RNG& rng, int n)
{
    static const double range[14] = {0.25, 0.08, 2e-3, 2e-3, 0.03, 0.1, 0.04, 0.01, 2e-3, 5e-4, 2e-3, 5e-4, 0.02, 0.02};
    if (n == 0)
        return Mat();
    Mat D(1, n, CV_64F);
    for (int i = 0; i < n; ++i)
        D.at<double>(i) = rng.uniform(-range[i], range[i]);
    return D;
}

ViewSpec randomView(RNG& rng, int numDist, double skew = 0)
{
    ViewSpec v;
    const double f = rng.uniform(1500., 3000.);
    // Draws in sequence (last argument first, the order g++ evaluated the former constructor arguments in): the
    // same views with every compiler.
    const double cy = rng.uniform(-30., 30.), aspect = rng.uniform(-0.01, 0.01), cx = rng.uniform(-30., 30.);
    v.A = Matx33d(f, skew, 800 + cx, 0, f * (1 + aspect), 600 + cy, 0, 0, 1);
    v.D = randomDistortion(rng, numDist);
    v.size = Size(1600, 1200);
    const double rz = rng.uniform(-0.2, 0.2), ry = rng.uniform(-0.2, 0.2), rx = rng.uniform(-0.2, 0.2);
    v.rvec = Vec3d(rx, ry, rz);
    const double tz = rng.uniform(-50., 50.), ty = rng.uniform(-50., 50.), tx = rng.uniform(-200., 200.);
    v.tvec = Vec3d(tx, ty, tz);
    return v;
}

Ptr<PinholeRigModel> makeRig(const std::vector<ViewSpec>& views)
{
    std::vector<Mat> A, D, r, t;
    std::vector<Size> sizes;
    for (const ViewSpec& v : views)
    {
        A.push_back(Mat(v.A));
        D.push_back(v.D);
        r.push_back(Mat(v.rvec));
        t.push_back(Mat(v.tvec));
        sizes.push_back(v.size);
    }
    return PinholeRigModel::createMultiView(A, D, sizes, r, t);
}

//! The two-camera rig of section 3 of the paper: f = 25 mm on 6 um pixels, k1 = 0.1, baseline 200 mm, 0.1 rad.
Ptr<PinholeRigModel> paperRig()
{
    const double f = 25.0 / 0.006;
    const Matx33d A(f, 0, 800, 0, f, 600, 0, 0, 1);
    const Matx<double, 1, 5> D(0.1, 0, 0, 0, 0);
    const Matx33d R(std::cos(0.1), 0, std::sin(0.1), 0, 1, 0, -std::sin(0.1), 0, std::cos(0.1));
    const Vec3d T = -(R * Vec3d(200, 0, 0));
    return PinholeRigModel::create(A, D, A, D, Size(1600, 1200), R, T);
}

//! World points in front of a view, inside a field of about +-24 x +-19 degrees, 300..3000 mm away.
std::vector<Point3d> pointsInFront(const ViewSpec& v, RNG& rng, int n)
{
    Matx33d R;
    Rodrigues(v.rvec, R);
    std::vector<Point3d> X;
    for (int i = 0; i < n; ++i)
    {
        const double z = rng.uniform(300., 3000.);
        const double yz = rng.uniform(-0.35, 0.35), xz = rng.uniform(-0.45, 0.45);  // in sequence, as randomView
        const Vec3d xc(z * xz, z * yz, z);
        const Vec3d w = R.t() * (xc - v.tvec);
        X.push_back(Point3d(w[0], w[1], w[2]));
    }
    return X;
}

Mat toMat(const Matx23d& m) { return Mat(m, true); }

//! -0.5, -0.5 + step, ... and the far edge size - 0.5: pixel coordinates covering an image side.
std::vector<double> gridCoordinates(int size, double step)
{
    std::vector<double> c;
    for (double x = -0.5; x < size - 0.5; x += step)
        c.push_back(x);
    c.push_back(size - 0.5);
    return c;
}

/** d(pixel)/dX of a view's projection by central differences (2 x 3). */
Mat numericPointJacobian(const ImageFormationModel& model, int view, const Vec3d& X)
{
    return su_test::numericJacobian(
        [&](const Mat& x, Mat& y) {
            Vec2d p;
            const bool ok = model.projectPoint(view, Vec3d(x.at<double>(0), x.at<double>(1), x.at<double>(2)), p) == STATUS_OK;
            y = Mat(p, true);
            return ok;
        },
        Mat(X, true));
}

//! d(u,v)/dk of projectPoint as a 2 x numParams() Mat.
Mat projectParamJacobian(const Ptr<ImageFormationModel>& model, int view, const Vec3d& X, Mat* dX = 0)
{
    Mat J(2, model->numParams(), CV_64F);
    Vec2d p;
    Matx23d jx;
    CV_Assert(model->projectPoint(view, X, p, &jx, J.ptr<double>()) == STATUS_OK);
    if (dX)
        *dX = toMat(jx);
    return J;
}

//! (c, v) of a ray as a 6x1 Mat.
Mat rayVector(const Ray& r)
{
    return (Mat_<double>(6, 1) << r.c[0], r.c[1], r.c[2], r.v[0], r.v[1], r.v[2]);
}


// ---- forward map ---------------------------------------------------------------------------------------

TEST(StereoUncertainty_PinholeRigModel, projectPointEqualsProjectPoints)
{
    RNG rng(20181201);
    for (int n : {0, 4, 5, 8, 12, 14})
    {
        // The tested view is the second one, so that its block of k does not start at 0.
        const ViewSpec v0 = randomView(rng, 5), v1 = randomView(rng, n);
        const Ptr<PinholeRigModel> rig = makeRig({v0, v1});
        const std::vector<Point3d> X = pointsInFront(v1, rng, 200);
        std::vector<Point2d> ref;
        projectPoints(X, v1.rvec, v1.tvec, v1.A, v1.D, ref);
        double maxErr = 0;
        for (size_t i = 0; i < X.size(); ++i)
        {
            Vec2d p;
            ASSERT_EQ(rig->projectPoint(1, Vec3d(X[i].x, X[i].y, X[i].z), p), STATUS_OK);
            maxErr = std::max(maxErr, cv::norm(p - Vec2d(ref[i].x, ref[i].y)));
        }
        EXPECT_LE(maxErr, kProjectTolPx) << n << " coefficients";
    }
}

TEST(StereoUncertainty_PinholeRigModel, projectJacobianEqualsProjectPointsJacobian)
{
    RNG rng(77);
    for (int n : {4, 5, 8, 12, 14})
    {
        const ViewSpec v0 = randomView(rng, 8), v1 = randomView(rng, n);
        const Ptr<PinholeRigModel> rig = makeRig({v0, v1});
        const std::vector<Point3d> X = pointsInFront(v1, rng, 20);
        std::vector<Point2d> ref;
        Mat jac;  // 2N x (rvec 3, tvec 3, fx fy, cx cy, distortion n)
        projectPoints(X, v1.rvec, v1.tvec, v1.A, v1.D, ref, jac);
        ASSERT_EQ(jac.cols, 10 + n);
        const int o = rig->paramOffset(1);
        std::vector<int> ours;  // our column of each column of projectPoints' Jacobian
        for (int k = 0; k < 3; ++k) ours.push_back(o + 5 + n + k);      // rvec
        for (int k = 0; k < 3; ++k) ours.push_back(o + 8 + n + k);      // tvec
        for (int k = 0; k < 4; ++k) ours.push_back(o + k);              // fx fy cx cy
        for (int k = 0; k < n; ++k) ours.push_back(o + 5 + k);          // distortion
        for (size_t i = 0; i < X.size(); ++i)
        {
            const Mat J = projectParamJacobian(rig, 1, Vec3d(X[i].x, X[i].y, X[i].z));
            Mat picked(2, jac.cols, CV_64F);
            for (int c = 0; c < jac.cols; ++c)
                J.col(ours[c]).copyTo(picked.col(c));
            EXPECT_TRUE(su_test::jacobianNear(picked, jac.rowRange(2 * (int)i, 2 * (int)i + 2), kAnalyticJacobianRelTol))
                << n << " coefficients, point " << i;
        }
    }
}

TEST(StereoUncertainty_PinholeRigModel, projectJacobiansMatchFiniteDifferences)
{
    RNG rng(4242);
    for (int n : {0, 4, 5, 8, 12, 14})
    {
        const ViewSpec v0 = randomView(rng, 4), v1 = randomView(rng, n, /*skew*/ 0.7);
        const Ptr<PinholeRigModel> rig = makeRig({v0, v1});
        const Mat k0 = [&] { Mat k; rig->getParams(k); return k; }();
        for (const Point3d& P : pointsInFront(v1, rng, 3))
        {
            const Vec3d X(P.x, P.y, P.z);
            Mat dX;
            const Mat dK = projectParamJacobian(rig, 1, X, &dX);
            const Mat numX = numericPointJacobian(*rig, 1, X);
            const Mat numK = su_test::numericJacobian(
                [&](const Mat& k, Mat& y) {
                    Vec2d p;
                    const bool ok = rig->withParams(k)->projectPoint(1, X, p) == STATUS_OK;
                    y = Mat(p, true);
                    return ok;
                },
                k0);
            EXPECT_TRUE(su_test::jacobianNear(dX, numX, kFdRelTol)) << n << " coefficients";
            EXPECT_TRUE(su_test::jacobianNear(dK, numK, kFdRelTol)) << n << " coefficients";
            // Zeros outside the view's block, exactly.
            EXPECT_EQ(countNonZero(dK.colRange(0, rig->paramOffset(1))), 0);
        }
    }
}

TEST(StereoUncertainty_PinholeRigModel, projectJacobiansAtIdentityPoseMatchFiniteDifferences)
{
    // View 0 of a rig from stereoCalibrate's outputs has the rotation vector 0, where cv::Rodrigues switches to
    // its small-angle branch.
    const Ptr<PinholeRigModel> rig = paperRig();
    Mat k0;
    rig->getParams(k0);
    for (const Vec3d& X : {Vec3d(0, 0, 2500), Vec3d(300, -200, 1000), Vec3d(-500, 400, 3000)})
        for (int view = 0; view < 2; ++view)
        {
            Mat dX;
            const Mat dK = projectParamJacobian(rig, view, X, &dX);
            const Mat numK = su_test::numericJacobian(
                [&](const Mat& k, Mat& y) {
                    Vec2d p;
                    const bool ok = rig->withParams(k)->projectPoint(view, X, p) == STATUS_OK;
                    y = Mat(p, true);
                    return ok;
                },
                k0);
            EXPECT_TRUE(su_test::jacobianNear(dK, numK, kFdRelTol)) << "view " << view << " X " << X;
        }
}

TEST(StereoUncertainty_PinholeRigModel, radialOnlyProjectionPathEqualsGeneralPathAndProjectPoints)
{
    // A view whose only non-zero distortion coefficients are k1 k2 k3 (no tilt, no rational, tangential or thin-prism
    // term) projects without d/dk through its own path (projectRadial), with d/dk through the general one: the two
    // give the same pixel and d/dX bit for bit, and both agree with cv::projectPoints (d/dX = d/dt R, since the
    // camera-frame point is R X + t; at zero skew, which projectPoints ignores) and with central differences. With
    // a skew too, and for a radial distortion that may fold (k1 < 0: the fold check of the Jacobian's determinant
    // runs).
    RNG rng(20261222);
    for (int n : {0, 4, 5, 8, 12, 14})
        for (const double skew : {0.0, 0.7})
        {
            ViewSpec v1 = randomView(rng, n, skew);
            for (int j = 0; j < n; ++j)
                if (j != 0 && j != 1 && j != 4)
                    v1.D.at<double>(j) = 0;
            if (n > 0 && skew != 0)
                v1.D.at<double>(0) = -std::abs(v1.D.at<double>(0));
            const Ptr<PinholeRigModel> rig = makeRig({randomView(rng, 5), v1});
            const std::vector<Point3d> X = pointsInFront(v1, rng, 30);
            std::vector<Point2d> ref;
            Mat jac;  // 2N x (rvec 3, tvec 3, ...)
            projectPoints(X, v1.rvec, v1.tvec, v1.A, v1.D, ref, jac);
            Matx33d R;
            Rodrigues(v1.rvec, R);
            for (size_t i = 0; i < X.size(); ++i)
            {
                const Vec3d Xi(X[i].x, X[i].y, X[i].z);
                Vec2d fast, general;
                Matx23d jFast, jGeneral;
                std::vector<double> dK(2 * rig->numParams());
                ASSERT_EQ(rig->projectPoint(1, Xi, fast, &jFast), STATUS_OK);
                ASSERT_EQ(rig->projectPoint(1, Xi, general, &jGeneral, dK.data()), STATUS_OK);
                for (int a = 0; a < 2; ++a)
                {
                    EXPECT_EQ(fast[a], general[a]) << n << " coefficients, point " << i;
                    for (int b = 0; b < 3; ++b)
                        EXPECT_EQ(jFast(a, b), jGeneral(a, b)) << n << " coefficients, point " << i;
                }
                Vec2d noJacobian;
                ASSERT_EQ(rig->projectPoint(1, Xi, noJacobian), STATUS_OK);
                EXPECT_EQ(noJacobian, fast);
                if (skew == 0)  // cv::projectPoints ignores the skew
                {
                    EXPECT_LE(cv::norm(fast - Vec2d(ref[i].x, ref[i].y)), kProjectTolPx) << n << " coefficients";
                    const Mat dt = jac.rowRange(2 * (int)i, 2 * (int)i + 2).colRange(3, 6);
                    EXPECT_TRUE(su_test::jacobianNear(toMat(jFast), dt * Mat(R), kAnalyticJacobianRelTol)) << n << " coefficients";
                }
                const Mat numX = numericPointJacobian(*rig, 1, Xi);
                EXPECT_TRUE(su_test::jacobianNear(toMat(jFast), numX, kFdRelTol)) << n << " coefficients";
            }
        }
}

TEST(StereoUncertainty_PinholeRigModel, skewEntersAsSkewTimesYd)
{
    // u = fx xd + skew yd + cx: the pixel with skew is the pixel without it, shifted by skew (v - cy) / fy.
    RNG rng(5);
    ViewSpec v = randomView(rng, 8);
    const Ptr<PinholeRigModel> plain = makeRig({v});
    const double skew = 2.5;
    v.A(0, 1) = skew;
    const Ptr<PinholeRigModel> skewed = makeRig({v});
    for (const Point3d& P : pointsInFront(v, rng, 50))
    {
        Vec2d p0, p1;
        ASSERT_EQ(plain->projectPoint(0, Vec3d(P.x, P.y, P.z), p0), STATUS_OK);
        ASSERT_EQ(skewed->projectPoint(0, Vec3d(P.x, P.y, P.z), p1), STATUS_OK);
        EXPECT_NEAR(p1[0], p0[0] + skew * (p0[1] - v.A(1, 2)) / v.A(1, 1), kProjectTolPx);
        EXPECT_EQ(p1[1], p0[1]);
    }
}

TEST(StereoUncertainty_PinholeRigModel, pointBehindView)
{
    const Ptr<PinholeRigModel> rig = paperRig();
    Vec2d p;
    // View 0 is the world frame: z = 0 is the plane of its projection centre.
    EXPECT_EQ(rig->projectPoint(0, Vec3d(10, 20, 0), p), STATUS_BEHIND_VIEW);
    EXPECT_EQ(rig->projectPoint(0, Vec3d(10, 20, -100), p), STATUS_BEHIND_VIEW);
    EXPECT_EQ(rig->projectPoint(0, Vec3d(0, 0, 0), p), STATUS_BEHIND_VIEW);
    // 100 mm behind view 1 along its optical axis.
    Mat R, t;
    rig->getPose(1, R, t);
    const Matx33d Rm(R);
    const Vec3d centre = -(Rm.t() * Vec3d(t)), axis = Rm.t() * Vec3d(0, 0, 1);
    EXPECT_EQ(rig->projectPoint(1, centre - 100 * axis, p), STATUS_BEHIND_VIEW);
    EXPECT_EQ(rig->projectPoint(1, centre + 100 * axis, p), STATUS_OK);
    // The batch call reports the status and NaN pixels.
    std::vector<Point3d> X{Point3d(10, 20, -100), Point3d(0, 0, 2000)};
    Mat uv, status;
    rig->project(0, X, uv, status);
    EXPECT_EQ(status.at<int>(0), STATUS_BEHIND_VIEW);
    EXPECT_TRUE(std::isnan(uv.at<double>(0, 0)) && std::isnan(uv.at<double>(0, 1)));
    EXPECT_EQ(status.at<int>(1), STATUS_OK);
}

TEST(StereoUncertainty_PinholeRigModel, nonFinitePointIsInvalidInput)
{
    const Ptr<PinholeRigModel> rig = paperRig();
    Vec2d p;
    Ray r;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(rig->projectPoint(0, Vec3d(nan, 0, 1000), p), STATUS_INVALID_INPUT);
    EXPECT_EQ(rig->backprojectPoint(0, Vec2d(100, nan), r), STATUS_INVALID_INPUT);
}

// ---- inverse map ---------------------------------------------------------------------------------------

TEST(StereoUncertainty_PinholeRigModel, backprojectThenProjectIsIdentity)
{
    RNG rng(31337);
    std::vector<Ptr<PinholeRigModel>> rigs{paperRig(), makeRig({randomView(rng, 8), randomView(rng, 12)}),
                                           makeRig({randomView(rng, 14, 1.5), randomView(rng, 5)})};
    const double step = 10;  // px: a dense grid over the whole image, edges included
    for (size_t m = 0; m < rigs.size(); ++m)
        for (int view = 0; view < 2; ++view)
        {
            const Size s = rigs[m]->imageSize(view);
            double maxErr = 0;
            int count = 0;
            for (double v : gridCoordinates(s.height, step))
                for (double u : gridCoordinates(s.width, step))
                {
                    Ray ray;
                    ASSERT_EQ(rigs[m]->backprojectPoint(view, Vec2d(u, v), ray), STATUS_OK) << u << " " << v;
                    EXPECT_NEAR(cv::norm(ray.v), 1, 1e-15);
                    Vec2d p;
                    ASSERT_EQ(rigs[m]->projectPoint(view, ray.c + 1000 * ray.v, p), STATUS_OK);
                    maxErr = std::max(maxErr, cv::norm(p - Vec2d(u, v)));
                    ++count;
                }
            EXPECT_GT(count, 19000);  // 161 x 121 grid points
            EXPECT_LE(maxErr, kRoundTripTolPx) << "rig " << m << " view " << view;
        }
}

TEST(StereoUncertainty_PinholeRigModel, backprojectAgreesWithUndistortPoints)
{
    RNG rng(2718);
    for (int n : {4, 5, 8, 12, 14})
    {
        const ViewSpec v = randomView(rng, n);
        const Ptr<PinholeRigModel> rig = makeRig({v});
        std::vector<Point2d> pixels, und;
        for (double y = -0.5; y < v.size.height; y += 40)
            for (double x = -0.5; x < v.size.width; x += 40)
                pixels.push_back(Point2d(x, y));
        undistortPoints(pixels, und, v.A, v.D, noArray(), noArray(),
                        TermCriteria(TermCriteria::COUNT + TermCriteria::EPS, 1000, 1e-12));
        Matx33d R;
        Rodrigues(v.rvec, R);
        double maxErr = 0;
        for (size_t i = 0; i < pixels.size(); ++i)
        {
            Ray ray;
            ASSERT_EQ(rig->backprojectPoint(0, Vec2d(pixels[i].x, pixels[i].y), ray), STATUS_OK);
            const Vec3d d = R * ray.v;  // camera frame
            maxErr = std::max(maxErr, v.A(0, 0) * cv::norm(Vec2d(d[0] / d[2] - und[i].x, d[1] / d[2] - und[i].y)));
        }
        EXPECT_LE(maxErr, kUndistortPointsTolPx) << n << " coefficients";
    }
}

TEST(StereoUncertainty_PinholeRigModel, backprojectJacobiansMatchFiniteDifferences)
{
    RNG rng(1618);
    for (int n : {0, 4, 5, 8, 12, 14})
    {
        const ViewSpec v0 = randomView(rng, 5), v1 = randomView(rng, n, /*skew*/ -0.8);
        const Ptr<PinholeRigModel> rig = makeRig({v0, v1});
        const int np = rig->numParams();
        Mat k0;
        rig->getParams(k0);
        for (int i = 0; i < 3; ++i)
        {
            const double v = rng.uniform(0., 1199.), u = rng.uniform(0., 1599.);  // in sequence, as randomView
            const Vec2d uv(u, v);
            Ray ray;
            Matx<double, 6, 2> dImage;
            Mat dK(6, np, CV_64F);
            ASSERT_EQ(rig->backprojectPoint(1, uv, ray, &dImage, dK.ptr<double>()), STATUS_OK);
            const Mat numImage = su_test::numericJacobian(
                [&](const Mat& x, Mat& y) {
                    Ray r;
                    const bool ok = rig->backprojectPoint(1, Vec2d(x.at<double>(0), x.at<double>(1)), r) == STATUS_OK;
                    y = rayVector(r);
                    return ok;
                },
                Mat(uv, true));
            const Mat numK = su_test::numericJacobian(
                [&](const Mat& k, Mat& y) {
                    Ray r;
                    const bool ok = rig->withParams(k)->backprojectPoint(1, uv, r) == STATUS_OK;
                    y = rayVector(r);
                    return ok;
                },
                k0);
            // numericJacobian's (yp - ym) / (2h) is evaluated by OpenCV as yp/(2h) - ym/(2h) with a fused
            // multiply-add, which leaves up to ~eps |y| / (2h) where the function is constant: the ray origin,
            // which does not depend on the pixel (analytic rows exactly 0).
            const double hMin = 1e-6 * std::max(1., std::min(std::abs(uv[0]), std::abs(uv[1])));
            const double fdNoise = 4 * DBL_EPSILON * cv::norm(ray.c, NORM_INF) / (2 * hMin);
            EXPECT_TRUE(su_test::jacobianNear(Mat(dImage, true), numImage, kFdRelTol, fdNoise)) << n << " coefficients";
            EXPECT_TRUE(su_test::jacobianNear(dK, numK, kFdRelTol)) << n << " coefficients";
            EXPECT_EQ(countNonZero(dK.colRange(0, rig->paramOffset(1))), 0);
        }
    }
}

// k1 = -0.5 alone: the distorted radius r (1 - r^2 / 2) peaks at r = sqrt(2/3), at 0.5443 (544 px from the
// centre with f = 1000 px). Pixels farther out are the image of no direction on the branch of the distortion
// that contains the centre.
Ptr<PinholeRigModel> stronglyDistortedView()
{
    return PinholeRigModel::createMultiView(std::vector<Mat>{Mat(Matx33d(1000, 0, 500, 0, 1000, 500, 0, 0, 1))},
                                            std::vector<Mat>{(Mat_<double>(1, 4) << -0.5, 0, 0, 0)},
                                            std::vector<Size>{Size(1000, 1000)}, std::vector<Mat>{Mat::zeros(3, 1, CV_64F)},
                                            std::vector<Mat>{Mat::zeros(3, 1, CV_64F)});
}

TEST(StereoUncertainty_PinholeRigModel, backprojectBeyondTheFoldOfStrongDistortionIsDistortionFold)
{
    const Ptr<PinholeRigModel> rig = stronglyDistortedView();
    RNG rng(99);
    std::vector<Point2d> far;
    for (int i = 0; i < 200; ++i)
    {
        const double rd = rng.uniform(0.56, 3.0), phi = rng.uniform(0., 2 * CV_PI);
        far.push_back(Point2d(500 + 1000 * rd * std::cos(phi), 500 + 1000 * rd * std::sin(phi)));
        Ray ray;
        EXPECT_EQ(rig->backprojectPoint(0, Vec2d(far.back().x, far.back().y), ray), STATUS_DISTORTION_FOLD)
            << "rd " << rd << " phi " << phi;
    }
    // Along an axis Newton's method from the distorted point would cycle between r = 0 and r = 1 for rd = 1.
    Ray ray;
    EXPECT_EQ(rig->backprojectPoint(0, Vec2d(1500, 500), ray), STATUS_DISTORTION_FOLD);
    // The batch call reports the status and NaN rays.
    Mat c, v, status;
    rig->backproject(0, far, c, v, status);
    for (int i = 0; i < (int)far.size(); ++i)
    {
        EXPECT_EQ(status.at<int>(i), STATUS_DISTORTION_FOLD);
        EXPECT_TRUE(std::isnan(v.at<double>(i, 0)));
    }
}

TEST(StereoUncertainty_PinholeRigModel, strongDistortionBelowTheFoldRoundTrips)
{
    const Ptr<PinholeRigModel> rig = stronglyDistortedView();
    RNG rng(100);
    double maxErr = 0;
    for (int i = 0; i < 200; ++i)
    {
        const double rd = rng.uniform(0., 0.54), phi = rng.uniform(0., 2 * CV_PI);
        const Vec2d uv(500 + 1000 * rd * std::cos(phi), 500 + 1000 * rd * std::sin(phi));
        Ray ray;
        ASSERT_EQ(rig->backprojectPoint(0, uv, ray), STATUS_OK) << "rd " << rd;
        // The ray lies on the branch containing the centre: its undistorted radius is below sqrt(2/3).
        EXPECT_LT(std::hypot(ray.v[0], ray.v[1]) / ray.v[2], std::sqrt(2. / 3));
        Vec2d p;
        ASSERT_EQ(rig->projectPoint(0, ray.c + 500 * ray.v, p), STATUS_OK);
        maxErr = std::max(maxErr, cv::norm(p - uv));
    }
    EXPECT_LE(maxErr, kRoundTripTolPx);
}

// ---- distortion fold-over ------------------------------------------------------------------------------

// The fold radius r* is bisected to adjacent doubles in r^2: relative 1e-16 in r, plus the rounding of the
// polynomials near their root (a few ulps over |dP/ds| ~ 1). 1e-12 leaves a wide margin and still catches a
// wrong root.
const double kFoldRadiusRelTol = 1e-12;

Ptr<PinholeRigModel> singleView(const Mat& D, const Size& size = Size(1000, 1000))
{
    return PinholeRigModel::createMultiView(std::vector<Mat>{Mat(Matx33d(1000, 0, 500, 0, 1000, 500, 0, 0, 1))},
                                            std::vector<Mat>{D}, std::vector<Size>{size},
                                            std::vector<Mat>{Mat::zeros(3, 1, CV_64F)},
                                            std::vector<Mat>{Mat::zeros(3, 1, CV_64F)});
}

TEST(StereoUncertainty_PinholeRigModel, foldRadiusInClosedForm)
{
    const double inf = std::numeric_limits<double>::infinity();
    // k1 = -0.5: r_d = r (1 - r^2/2) peaks where 1 - 1.5 r^2 = 0.
    EXPECT_NEAR(stronglyDistortedView()->distortionFoldRadius(0), std::sqrt(2. / 3), kFoldRadiusRelTol);
    // k1 = -0.5, k2 = 0.1: dr_d/dr = 1 - 1.5 r^2 + 0.5 r^4 = 0.5 (r^2 - 1)(r^2 - 2): the first maximum at r = 1.
    EXPECT_NEAR(singleView((Mat_<double>(1, 4) << -0.5, 0.1, 0, 0))->distortionFoldRadius(0), 1, kFoldRadiusRelTol);
    // k3 = -0.1 alone: dr_d/dr = 1 - 0.7 r^6.
    EXPECT_NEAR(singleView((Mat_<double>(1, 5) << 0, 0, 0, 0, -0.1))->distortionFoldRadius(0),
                std::pow(1 / 0.7, 1. / 6), kFoldRadiusRelTol);
    // stereo_calib.cpp's rational model (k1, k2, k6; k3 = k4 = k5 = 0): the numerator is still positive where
    // 1 + k6 r^6 vanishes, so r_d grows to +inf at that pole, r* = (-1/k6)^(1/6) (1.1652 and 1.3131).
    const Ptr<PinholeRigModel> sc = su_test::stereoCalibRig();
    for (int view = 0; view < 2; ++view)
    {
        const Mat D = sc->distCoeffs(view);
        ASSERT_EQ(D.cols, 14);
        const double k1 = D.at<double>(0), k2 = D.at<double>(1), k6 = D.at<double>(7);
        const double pole = std::pow(-1 / k6, 1. / 6), s = pole * pole;
        ASSERT_GT(1 + k1 * s + k2 * s * s, 0);
        EXPECT_NEAR(sc->distortionFoldRadius(view), pole, kFoldRadiusRelTol * pole) << "view " << view;
    }
    EXPECT_NEAR(sc->distortionFoldRadius(0), 1.1652, 1e-4);
    EXPECT_NEAR(sc->distortionFoldRadius(1), 1.3131, 1e-4);
    // Monotonic distortions never fold: the paper rig (k1 = 0.1), none, tangential terms only (radially none).
    EXPECT_EQ(paperRig()->distortionFoldRadius(1), inf);
    EXPECT_EQ(singleView(Mat())->distortionFoldRadius(0), inf);
    EXPECT_EQ(singleView((Mat_<double>(1, 4) << 0, 0, 0.01, -0.01))->distortionFoldRadius(0), inf);
    // withParams() recomputes it from the new coefficients.
    Mat k;
    stronglyDistortedView()->getParams(k);
    k.at<double>(5) = -0.125;  // k1: 1 + 3 k1 r^2 = 0 at r* = sqrt(1 / 0.375)
    EXPECT_NEAR(stronglyDistortedView()->withParams(k).dynamicCast<PinholeRigModel>()->distortionFoldRadius(0),
                std::sqrt(1 / 0.375), kFoldRadiusRelTol * 2);
}

// The case: stereo_calib's rig at z = 15 squares. cv::projectPoints (and this model before the fold
// check) maps x = 27 to u1 = 417 and x = 18 to u1 = -883, both plausible pixels of other directions.
TEST(StereoUncertainty_PinholeRigModel, projectBeyondTheFoldIsDistortionFold)
{
    const Ptr<PinholeRigModel> rig = su_test::stereoCalibRig();
    Vec2d p;
    EXPECT_EQ(rig->projectPoint(0, Vec3d(27, 0, 15), p), STATUS_DISTORTION_FOLD);
    EXPECT_EQ(rig->projectPoint(0, Vec3d(18, 0, 15), p), STATUS_DISTORTION_FOLD);
    Matx23d dX;
    std::vector<double> dK(2 * rig->numParams());
    EXPECT_EQ(rig->projectPoint(0, Vec3d(27, 0, 15), p, &dX, dK.data()), STATUS_DISTORTION_FOLD);
    // Along x at z = 15, in both views: a point projects if and only if it is inside the view's fold radius,
    // and every pixel it gets is the image of its own direction (the back-projected ray points at it).
    for (int view = 0; view < 2; ++view)
    {
        Mat Rm, tm;
        rig->getPose(view, Rm, tm);
        const Matx33d R(Rm);
        const Vec3d t(tm);
        const double rStar = rig->distortionFoldRadius(view);
        int ok = 0, folded = 0;
        for (double x = -30; x <= 30; x += 0.01)
        {
            const Vec3d X(x, 0.5, 15), xc = R * X + t;
            const double r = std::hypot(xc[0], xc[1]) / xc[2];
            if (std::abs(r / rStar - 1) < 1e-9)
                continue;  // within rounding of the boundary
            const int st = rig->projectPoint(view, X, p);
            if (r > rStar)
            {
                EXPECT_EQ(st, STATUS_DISTORTION_FOLD) << "view " << view << " x " << x;
                ++folded;
                continue;
            }
            ASSERT_EQ(st, STATUS_OK) << "view " << view << " x " << x;
            ++ok;
            Ray ray;
            ASSERT_EQ(rig->backprojectPoint(view, p, ray), STATUS_OK) << "view " << view << " x " << x;
            EXPECT_LE(cv::norm(ray.v - normalize(X - ray.c)), 1e-9) << "view " << view << " x " << x;
        }
        EXPECT_GT(ok, 2000);
        EXPECT_GT(folded, 1000);
    }
    // The batch call reports the status and NaN pixels.
    Mat uv, status;
    rig->project(0, std::vector<Point3d>{Point3d(27, 0, 15), Point3d(5, 0, 15)}, uv, status);
    EXPECT_EQ(status.at<int>(0), STATUS_DISTORTION_FOLD);
    EXPECT_TRUE(std::isnan(uv.at<double>(0, 0)));
    EXPECT_EQ(status.at<int>(1), STATUS_OK);
}

// A 14-coefficient distortion whose r_d(r) rises to a maximum, dips and rises again (k1 = -0.5, k2 = 0.1
// with small rational and tilt terms): a pixel beyond r_d(r*) has a preimage only on the outer rising branch,
// where Newton's method converges with a positive Jacobian and radial factor. That is a wrong ray, not an
// undistortion: it must be reported.
TEST(StereoUncertainty_PinholeRigModel, backprojectBeyondTheFoldOf14CoefficientsReportsFailure)
{
    const Mat D = (Mat_<double>(1, 14) << -0.5, 0.1, 0, 0, 0.002, 0.01, -0.005, 0.001, 0, 0, 0, 0, 0, 0);
    const Ptr<PinholeRigModel> rig = singleView(D, Size(2000, 2000));
    const double* k = D.ptr<double>();
    const auto rd = [&](double r) {
        const double s = r * r;
        return r * (1 + s * (k[0] + s * (k[1] + s * k[4]))) / (1 + s * (k[5] + s * (k[6] + s * k[7])));
    };
    // r* against a dense scan of r_d (step 1e-6).
    double rMax = 0;
    for (double r = 1e-6; r < 3; r += 1e-6)
        if (rd(r) <= rd(r - 1e-6))
        {
            rMax = r - 1e-6;
            break;
        }
    EXPECT_NEAR(rig->distortionFoldRadius(0), rMax, 2e-6);
    const double rdStar = rd(rMax);
    RNG rng(7);
    for (int i = 0; i < 300; ++i)
    {
        const double phi = rng.uniform(0., 2 * CV_PI);
        // beyond the fold's image: no ray on the branch of the image centre
        const double far = rng.uniform(rdStar * 1.0001, 1.5);
        Ray ray;
        EXPECT_EQ(rig->backprojectPoint(0, Vec2d(500 + 1000 * far * std::cos(phi), 500 + 1000 * far * std::sin(phi)), ray),
                  STATUS_DISTORTION_FOLD)
            << "r_d " << far;
        // inside: the ray of the branch of the centre, which projects back onto the pixel
        const double nearR = rng.uniform(0., rdStar * 0.9999);
        const Vec2d uv(500 + 1000 * nearR * std::cos(phi), 500 + 1000 * nearR * std::sin(phi));
        ASSERT_EQ(rig->backprojectPoint(0, uv, ray), STATUS_OK) << "r_d " << nearR;
        EXPECT_LT(std::hypot(ray.v[0], ray.v[1]) / ray.v[2], rMax);
        Vec2d p;
        ASSERT_EQ(rig->projectPoint(0, ray.c + 100 * ray.v, p), STATUS_OK);
        EXPECT_LE(cv::norm(p - uv), kRoundTripTolPx);
    }
}

// Tangential terms are not radially symmetric and are checked per point: with p1 = 0.3 (absurdly strong) the
// Jacobian of the distortion, det = (1 + 2 p1 y)(1 + 6 p1 y) - 4 p1^2 x^2, is negative for x = 0 and
// -1/(2 p1) < y < -1/(6 p1), although the radial part (none) never folds.
// Inside the fold radius every pixel is the image of one direction, also near a pole of the rational factor
// (stereo_calib's view 1, r* = 1.165: between 0.9 r* and 0.9995 r* the pixels run from u ~ 800 to ~ 9e4 px;
// stereo_calib writes no image size, so none of them is outside the image). There dr_d/dr grows like
// 1/(r* - r)^2, and rounding the undistorted point to doubles alone leaves a residual of |dr_d/dr| ulp(r) in
// the distorted coordinates, above a tolerance fixed there: about half of these pixels and of their neighbours
// failed as no_convergence (from u ~ 3000 px on), and Monte Carlo at (17.4, 0, 15) dropped 91% of its samples
// with status ok, its sigma x 5% below linearization's.
TEST(StereoUncertainty_PinholeRigModel, pixelsNearThePoleOfTheRationalModelBackproject)
{
    const Ptr<PinholeRigModel> rig = su_test::stereoCalibRig();
    const double rStar = rig->distortionFoldRadius(0);
    Mat Rm, tm;
    rig->getPose(0, Rm, tm);
    const Matx33d R(Rm);
    const Vec3d t(tm);
    const Vec2d c(rig->cameraMatrix(0).at<double>(0, 2), rig->cameraMatrix(0).at<double>(1, 2));
    RNG rng(11);
    for (int i = 0; i < 2000; ++i)
    {
        const double r = rStar * rng.uniform(0.9, 0.9995), phi = rng.uniform(0., 2 * CV_PI);
        const Vec3d X = R.t() * (Vec3d(r * std::cos(phi), r * std::sin(phi), 1) * 10 - t);
        Vec2d uv;
        ASSERT_EQ(STATUS_OK, rig->projectPoint(0, X, uv)) << "r " << r;
        Ray ray;
        ASSERT_EQ(STATUS_OK, rig->backprojectPoint(0, uv, ray)) << "r / r* " << r / rStar << " pixel " << uv;
        EXPECT_LE(cv::norm(ray.v - normalize(X - ray.c)), 1e-9) << "r / r* " << r / rStar;
        // A neighbour half a pixel further out (a direction still inside r*) and one further in come back
        // onto themselves: relative to their distance from the principal point, the round trip is exact to
        // the conditioning r / (r* - r) <= 2000 times a few ulps (~4e-12), here with a margin of 25.
        for (const double du : {0.5, -0.5})
        {
            const Vec2d q = uv + du * Vec2d(std::cos(phi), std::sin(phi));
            ASSERT_EQ(STATUS_OK, rig->backprojectPoint(0, q, ray)) << "r / r* " << r / rStar << " pixel " << q;
            Vec2d back;
            ASSERT_EQ(STATUS_OK, rig->projectPoint(0, ray.c + 10 * ray.v, back));
            EXPECT_LE(cv::norm(back - q), kRoundTripTolPx + 1e-10 * cv::norm(q - c)) << "pixel " << q;
        }
    }
}

TEST(StereoUncertainty_PinholeRigModel, tangentialFoldIsDistortionFold)
{
    const Ptr<PinholeRigModel> rig = singleView((Mat_<double>(1, 4) << 0, 0, 0.3, 0));
    Vec2d p;
    EXPECT_EQ(rig->projectPoint(0, Vec3d(0, -1, 1) * 100, p), STATUS_DISTORTION_FOLD);
    EXPECT_EQ(rig->projectPoint(0, Vec3d(0, -0.8, 1) * 100, p), STATUS_DISTORTION_FOLD);
    ASSERT_EQ(rig->projectPoint(0, Vec3d(0, -0.3, 1) * 100, p), STATUS_OK);
    Ray ray;
    ASSERT_EQ(rig->backprojectPoint(0, p, ray), STATUS_OK);
    EXPECT_LE(cv::norm(ray.v - normalize(Vec3d(0, -0.3, 1))), 1e-9);
}

// ---- construction, accessors, parameters -------------------------------------------------------------

TEST(StereoUncertainty_PinholeRigModel, createFromStereoCalibrateOutputs)
{
    RNG rng(8);
    const ViewSpec a = randomView(rng, 5), b = randomView(rng, 14, 0.3);
    Matx33d R;
    Rodrigues(b.rvec, R);
    const Ptr<PinholeRigModel> rig = PinholeRigModel::create(a.A, a.D, b.A, b.D, Size(1600, 1200), R, b.tvec);
    ASSERT_EQ(rig->numViews(), 2);
    EXPECT_TRUE(rig->hasExplicitForward());
    EXPECT_EQ(rig->getDefaultName(), "StereoUncertainty.PinholeRigModel");
    EXPECT_EQ(rig->numParams(), (11 + 5) + (11 + 14));
    EXPECT_EQ(rig->paramOffset(0), 0);
    EXPECT_EQ(rig->paramOffset(1), 16);
    EXPECT_EQ(rig->imageSize(1), Size(1600, 1200));
    EXPECT_EQ(cv::norm(rig->cameraMatrix(1), Mat(b.A), NORM_INF), 0);
    EXPECT_EQ(cv::norm(rig->distCoeffs(0), a.D, NORM_INF), 0);
    EXPECT_EQ(rig->distCoeffs(1).cols, 14);
    Mat R0, t0, R1, t1;
    rig->getPose(0, R0, t0);
    rig->getPose(1, R1, t1);
    EXPECT_EQ(cv::norm(R0, Mat::eye(3, 3, CV_64F), NORM_INF), 0);
    EXPECT_EQ(cv::norm(t0, NORM_INF), 0);
    EXPECT_LE(cv::norm(R1, Mat(R), NORM_INF), kRodriguesRoundTripTol);
    EXPECT_EQ(cv::norm(t1, Mat(b.tvec), NORM_INF), 0);
    const std::vector<String> names = rig->paramNames();
    const std::vector<String> view1(names.begin() + 16, names.end());
    const std::vector<String> expected{"view1.fx", "view1.fy", "view1.cx", "view1.cy", "view1.skew", "view1.k1",
                                       "view1.k2", "view1.p1", "view1.p2", "view1.k3", "view1.k4", "view1.k5",
                                       "view1.k6", "view1.s1", "view1.s2", "view1.s3", "view1.s4", "view1.taux",
                                       "view1.tauy", "view1.rx", "view1.ry", "view1.rz", "view1.tx", "view1.ty",
                                       "view1.tz"};
    EXPECT_EQ(view1, expected);
    EXPECT_EQ(names[5], "view0.k1");
    EXPECT_EQ(names[9], "view0.k3");
    EXPECT_EQ(names[10], "view0.rx");
    EXPECT_EQ(names[13], "view0.tx");
    // k holds the values named.
    Mat k;
    rig->getParams(k);
    ASSERT_EQ(k.rows, rig->numParams());
    EXPECT_EQ(k.at<double>(16 + 4), 0.3);                    // view1.skew
    EXPECT_EQ(k.at<double>(16 + 18), b.D.at<double>(13));     // view1.tauy
    EXPECT_LE(std::abs(k.at<double>(16 + 19) - b.rvec[0]), kRodriguesRoundTripTol);  // view1.rx
    EXPECT_EQ(k.at<double>(16 + 24), b.tvec[2]);              // view1.tz
}

TEST(StereoUncertainty_PinholeRigModel, rotationMatrixAndVectorGiveTheSameModel)
{
    RNG rng(9);
    const ViewSpec a = randomView(rng, 5), b = randomView(rng, 8);
    Matx33d R;
    Rodrigues(b.rvec, R);
    const Ptr<PinholeRigModel> fromMatrix = PinholeRigModel::create(a.A, a.D, b.A, b.D, Size(), R, b.tvec);
    const Ptr<PinholeRigModel> fromVector = PinholeRigModel::create(a.A, a.D, b.A, b.D, Size(), b.rvec, b.tvec);
    Mat k1, k2;
    fromMatrix->getParams(k1);
    fromVector->getParams(k2);
    EXPECT_LE(cv::norm(k1, k2, NORM_INF), kRodriguesRoundTripTol);
}

TEST(StereoUncertainty_PinholeRigModel, withParamsOfOwnParamsIsTheSameModel)
{
    RNG rng(10);
    const Ptr<PinholeRigModel> rig = makeRig({randomView(rng, 14, 0.4), randomView(rng, 0)});
    Mat k;
    rig->getParams(k);
    const Ptr<ImageFormationModel> copy = rig->withParams(k);
    Mat k2;
    copy->getParams(k2);
    EXPECT_EQ(cv::norm(k, k2, NORM_INF), 0);
    const Vec3d X(100, -50, 1500);
    for (int view = 0; view < 2; ++view)
    {
        Vec2d p1, p2;
        ASSERT_EQ(rig->projectPoint(view, X, p1), STATUS_OK);
        ASSERT_EQ(copy->projectPoint(view, X, p2), STATUS_OK);
        EXPECT_EQ(p1, p2);  // bit-identical: the same rotation vector gives the same rotation matrix
    }
}

TEST(StereoUncertainty_PinholeRigModel, withParamsRederivesOnlyWhatChangedWithTheSameResult)
{
    // withParams() (and the propagators' in-place updates) recompute a view's rotation, distortion fold radius
    // and tilt only when their parameters changed. For each single parameter changed from k, that model must
    // equal, bit for bit, the one reached from parameters that all differ (where everything is recomputed):
    // projections with both Jacobians, and back-projected rays with theirs.
    RNG rng(12);
    const Ptr<PinholeRigModel> rig = makeRig({randomView(rng, 14, 0.4), randomView(rng, 5)});
    Mat k;
    rig->getParams(k);
    const int np = k.rows;
    Mat kAll = k.clone();
    for (int i = 0; i < np; ++i)
        kAll.at<double>(i) += 1e-4 * std::max(1.0, std::abs(k.at<double>(i)));
    const Ptr<ImageFormationModel> allChanged = rig->withParams(kAll);
    const Vec3d X(100, -50, 1500);
    for (int i = 0; i < np; ++i)
    {
        Mat ki = k.clone();
        ki.at<double>(i) += 1e-3 * std::max(1.0, std::abs(k.at<double>(i)));
        const Ptr<ImageFormationModel> a = rig->withParams(ki), b = allChanged->withParams(ki);
        for (int view = 0; view < 2; ++view)
        {
            Vec2d qa, qb;
            Matx23d Ja, Jb;
            std::vector<double> dka(2 * np), dkb(2 * np);
            ASSERT_EQ(STATUS_OK, a->projectPoint(view, X, qa, &Ja, dka.data()));
            ASSERT_EQ(STATUS_OK, b->projectPoint(view, X, qb, &Jb, dkb.data()));
            EXPECT_EQ(qa, qb) << "parameter " << i << " view " << view;
            EXPECT_EQ(Ja, Jb) << "parameter " << i << " view " << view;
            EXPECT_EQ(dka, dkb) << "parameter " << i << " view " << view;
            Ray ra, rb;
            Matx<double, 6, 2> Ia, Ib;
            std::vector<double> rka(6 * np), rkb(6 * np);
            ASSERT_EQ(STATUS_OK, a->backprojectPoint(view, qa, ra, &Ia, rka.data()));
            ASSERT_EQ(STATUS_OK, b->backprojectPoint(view, qa, rb, &Ib, rkb.data()));
            EXPECT_EQ(ra.c, rb.c) << "parameter " << i << " view " << view;
            EXPECT_EQ(ra.v, rb.v) << "parameter " << i << " view " << view;
            EXPECT_EQ(Ia, Ib) << "parameter " << i << " view " << view;
            EXPECT_EQ(rka, rkb) << "parameter " << i << " view " << view;
        }
    }
}

TEST(StereoUncertainty_PinholeRigModel, isInImageUsesPixelCentreConvention)
{
    const Ptr<PinholeRigModel> rig = paperRig();  // 1600 x 1200
    EXPECT_TRUE(rig->isInImage(0, Point2d(-0.5, -0.5)));
    EXPECT_TRUE(rig->isInImage(0, Point2d(1599.5, 1199.5)));
    EXPECT_FALSE(rig->isInImage(0, Point2d(-0.5 - 1e-9, 600)));
    EXPECT_FALSE(rig->isInImage(0, Point2d(800, 1199.5 + 1e-9)));
    EXPECT_FALSE(rig->isInImage(1, Point2d(1600, 600)));
    // Unknown image size: every finite pixel.
    RNG rng(11);
    ViewSpec v = randomView(rng, 4);
    v.size = Size();
    const Ptr<PinholeRigModel> unknown = makeRig({v});
    EXPECT_EQ(unknown->imageSize(0), Size());
    EXPECT_TRUE(unknown->isInImage(0, Point2d(-1e6, 1e7)));
}

TEST(StereoUncertainty_PinholeRigModel, emptyRigForRead)
{
    const Ptr<PinholeRigModel> rig = PinholeRigModel::create();
    EXPECT_TRUE(rig->empty());
    EXPECT_EQ(rig->numViews(), 0);
    EXPECT_EQ(rig->numParams(), 0);
    Vec2d p;
    EXPECT_TRUE(throwsNaming([&] { rig->projectPoint(0, Vec3d(0, 0, 1), p); }, "view must be in [0, 0), got 0"));
}

TEST(StereoUncertainty_PinholeRigModel, invalidViewIndexThrows)
{
    const Ptr<PinholeRigModel> rig = paperRig();
    Vec2d p;
    Ray r;
    EXPECT_TRUE(throwsNaming([&] { rig->projectPoint(2, Vec3d(0, 0, 1), p); }, "view must be in [0, 2), got 2"));
    EXPECT_TRUE(throwsNaming([&] { rig->backprojectPoint(-1, Vec2d(0, 0), r); }, "view must be in [0, 2), got -1"));
    EXPECT_TRUE(throwsNaming([&] { rig->cameraMatrix(5); }, "view must be in [0, 2), got 5"));
}

// ---- rejected inputs -------------------------------------------------------------------------------------

struct StereoArgs
{
    Mat A1, D1, A2, D2, R, T;
    Size size;
    StereoArgs()
    {
        const double f = 2000;
        A1 = Mat(Matx33d(f, 0, 800, 0, f, 600, 0, 0, 1));
        A2 = A1.clone();
        D1 = (Mat_<double>(1, 5) << 0.1, 0, 0, 0, 0);
        D2 = D1.clone();
        R = Mat(Matx33d(std::cos(0.1), 0, std::sin(0.1), 0, 1, 0, -std::sin(0.1), 0, std::cos(0.1)));
        T = (Mat_<double>(3, 1) << -200, 0, 0);
        size = Size(1600, 1200);
    }
    Ptr<PinholeRigModel> create() const { return PinholeRigModel::create(A1, D1, A2, D2, size, R, T); }
};

TEST(StereoUncertainty_PinholeRigModel, createAcceptsValidArguments)
{
    EXPECT_NO_THROW(StereoArgs().create());
    StereoArgs a;
    a.D1 = Mat();  // no distortion
    a.D2 = Mat::zeros(14, 1, CV_32F);
    a.size = Size();
    EXPECT_NO_THROW(a.create());
}

TEST(StereoUncertainty_PinholeRigModel, createRejectsNonOrthonormalRotation)
{
    StereoArgs a;
    a.R = a.R * (1 + 1e-5);
    EXPECT_TRUE(throwsNaming([&] { a.create(); }, "R must be a rotation matrix to 1e-6: |R^T R - I| = 2e-05"));
}

TEST(StereoUncertainty_PinholeRigModel, createRejectsReflection)
{
    StereoArgs a;
    a.R = Mat(Matx33d(1, 0, 0, 0, 1, 0, 0, 0, -1));
    EXPECT_TRUE(throwsNaming([&] { a.create(); }, "R must be a rotation matrix to 1e-6"));
    EXPECT_TRUE(throwsNaming([&] { a.create(); }, "det = -1"));
}

TEST(StereoUncertainty_PinholeRigModel, createRejectsInvalidDistortionLength)
{
    for (int n : {1, 3, 6, 7, 13, 15})
    {
        StereoArgs a;
        a.D2 = Mat::zeros(1, n, CV_64F);
        EXPECT_TRUE(throwsNaming([&] { a.create(); }, format("distCoeffs2 must have 0, 4, 5, 8, 12 or 14 coefficients "
                                                             "(a row or column vector), got 1x%d CV_64F", n)));
    }
    StereoArgs a;
    a.D1 = Mat::zeros(2, 4, CV_64F);
    EXPECT_TRUE(throwsNaming([&] { a.create(); }, "distCoeffs1 must have 0, 4, 5, 8, 12 or 14 coefficients"));
}

TEST(StereoUncertainty_PinholeRigModel, createRejectsNonPositiveFocalLength)
{
    StereoArgs a;
    a.A1.at<double>(0, 0) = 0;
    EXPECT_TRUE(throwsNaming([&] { a.create(); }, "cameraMatrix1 must have fx > 0 and fy > 0, got fx = 0"));
    StereoArgs b;
    b.A2.at<double>(1, 1) = -5;
    EXPECT_TRUE(throwsNaming([&] { b.create(); }, "cameraMatrix2 must have fx > 0 and fy > 0, got fx = 2000, fy = -5"));
}

TEST(StereoUncertainty_PinholeRigModel, createRejectsWrongShapes)
{
    StereoArgs a;
    a.A2 = Mat::eye(2, 3, CV_64F);
    EXPECT_TRUE(throwsNaming([&] { a.create(); }, "cameraMatrix2 must be a 3x3 CV_64F matrix, got 2x3 CV_64F"));
    StereoArgs b;
    b.T = Mat::zeros(2, 1, CV_64F);
    EXPECT_TRUE(throwsNaming([&] { b.create(); }, "T must be a 3x1 translation vector (mm), got 2x1 CV_64F"));
    StereoArgs c;
    c.R = Mat::zeros(2, 2, CV_64F);
    EXPECT_TRUE(throwsNaming([&] { c.create(); }, "R must be a 3x3 rotation matrix or a 3x1 rotation vector, got 2x2"));
    StereoArgs d;
    d.A1.at<double>(2, 2) = 2;
    EXPECT_TRUE(throwsNaming([&] { d.create(); }, "cameraMatrix1 must have the form [fx skew cx; 0 fy cy; 0 0 1]"));
    StereoArgs e;
    e.size = Size(1600, 0);
    EXPECT_TRUE(throwsNaming([&] { e.create(); }, "imageSize must be positive, or 0x0 for unknown, got 1600x0"));
}

TEST(StereoUncertainty_PinholeRigModel, createRejectsNonFiniteValues)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    StereoArgs a;
    a.T.at<double>(1) = nan;
    EXPECT_TRUE(throwsNaming([&] { a.create(); }, "T must be finite, entry (0,1) is nan"));
    StereoArgs b;
    b.D1.at<double>(2) = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(throwsNaming([&] { b.create(); }, "distCoeffs1 must be finite, entry (0,2) is inf"));
    StereoArgs c;
    c.A2.at<double>(0, 2) = nan;
    EXPECT_TRUE(throwsNaming([&] { c.create(); }, "cameraMatrix2 must be finite, entry (0,2) is nan"));
}

TEST(StereoUncertainty_PinholeRigModel, createMultiViewNamesTheEntry)
{
    RNG rng(12);
    const ViewSpec v = randomView(rng, 5);
    const std::vector<Mat> A{Mat(v.A), Mat(v.A), Mat(v.A)}, D{v.D, v.D, Mat()};
    const std::vector<Size> sizes(3, v.size);
    std::vector<Mat> r{Mat(v.rvec), Mat(v.rvec), Mat(v.rvec)}, t{Mat(v.tvec), Mat(v.tvec), Mat(v.tvec)};
    EXPECT_EQ(PinholeRigModel::createMultiView(A, D, sizes, r, t)->numViews(), 3);
    // vector<Vec3d> / vector<Matx33d> are accepted as well
    EXPECT_EQ(PinholeRigModel::createMultiView(std::vector<Matx33d>(3, v.A), noArray(), std::vector<Size>(),
                                               std::vector<Vec3d>(3, v.rvec), std::vector<Vec3d>(3, v.tvec))
                  ->numParams(), 33);
    std::vector<Mat> badR = r;
    badR[1] = Mat(Matx33d(2, 0, 0, 0, 1, 0, 0, 0, 1));
    EXPECT_TRUE(throwsNaming([&] { PinholeRigModel::createMultiView(A, D, sizes, badR, t); },
                             "rvecs[1] must be a rotation matrix to 1e-6"));
    std::vector<Mat> badD = D;
    badD[2] = Mat::zeros(1, 3, CV_64F);
    EXPECT_TRUE(throwsNaming([&] { PinholeRigModel::createMultiView(A, badD, sizes, r, t); },
                             "distCoeffs[2] must have 0, 4, 5, 8, 12 or 14 coefficients"));
    EXPECT_TRUE(throwsNaming([&] { PinholeRigModel::createMultiView(A, D, sizes, r, std::vector<Mat>(t.begin(), t.end() - 1)); },
                             "tvecs must have one entry per view (3), got 2"));
    EXPECT_TRUE(throwsNaming([&] { PinholeRigModel::createMultiView(A, D, std::vector<Size>(2), r, t); },
                             "imageSizes must have one entry per view (3) or none, got 2"));
    EXPECT_TRUE(throwsNaming([&] { PinholeRigModel::createMultiView(std::vector<Mat>(), D, sizes, r, t); },
                             "cameraMatrices must hold at least one 3x3 camera matrix"));
    std::vector<Mat> badA = A;
    badA[0] = Mat::eye(3, 4, CV_64F);
    EXPECT_TRUE(throwsNaming([&] { PinholeRigModel::createMultiView(badA, D, sizes, r, t); },
                             "cameraMatrices[0] must be a 3x3 CV_64F matrix, got 3x4 CV_64F"));
}

TEST(StereoUncertainty_PinholeRigModel, withParamsRejectsNonFiniteEntry)
{
    const Ptr<PinholeRigModel> rig = StereoArgs().create();
    Mat k;
    rig->getParams(k);
    k.at<double>(3) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(throwsNaming([&] { rig->withParams(k); }, "params[3] (view0.cy) must be finite, got nan"));
}

TEST(StereoUncertainty_PinholeRigModel, withParamsRejectsWrongLength)
{
    const Ptr<PinholeRigModel> rig = StereoArgs().create();
    EXPECT_TRUE(throwsNaming([&] { rig->withParams(Mat::ones(31, 1, CV_64F)); },
                             "params must have numParams() = 32 entries, got 31"));
    EXPECT_TRUE(throwsNaming([&] { rig->withParams(Mat::ones(4, 8, CV_64F)); }, "params must be a 1-channel CV_64F vector"));
}

TEST(StereoUncertainty_PinholeRigModel, withParamsRejectsTiltOutOfRange)
{
    StereoArgs a;
    a.D2 = Mat::zeros(1, 14, CV_64F);
    const Ptr<PinholeRigModel> rig = a.create();
    Mat k;
    rig->getParams(k);
    k.at<double>(16 + 17) = 2;  // view1.taux
    EXPECT_TRUE(throwsNaming([&] { rig->withParams(k); }, "params[33] (view1.taux) must be a tilt angle in (-pi/2, pi/2)"));
}

TEST(StereoUncertainty_PinholeRigModel, withParamsRejectsNonPositiveFocalLength)
{
    const Ptr<PinholeRigModel> rig = StereoArgs().create();
    Mat k;
    rig->getParams(k);
    k.at<double>(17) = -1;  // view1.fy
    EXPECT_TRUE(throwsNaming([&] { rig->withParams(k); }, "params[17] (view1.fy) must be positive, got -1"));
}

// ---- file format -----------------------------------------------------------------------------------------

Ptr<PinholeRigModel> ioRig()
{
    RNG rng(13);
    ViewSpec a = randomView(rng, 0), b = randomView(rng, 5), c = randomView(rng, 14, 0.25);
    a.size = Size();  // unknown
    return makeRig({a, b, c});
}

void expectSameRig(const Ptr<PinholeRigModel>& expected, const Ptr<PinholeRigModel>& actual)
{
    ASSERT_EQ(actual->numViews(), expected->numViews());
    ASSERT_EQ(actual->numParams(), expected->numParams());
    EXPECT_EQ(actual->paramNames(), expected->paramNames());
    Mat k1, k2;
    expected->getParams(k1);
    actual->getParams(k2);
    EXPECT_LE(cv::norm(k1, k2, NORM_INF), kRodriguesRoundTripTol * std::max(1., cv::norm(k1, NORM_INF)));
    for (int i = 0; i < expected->numViews(); ++i)
    {
        EXPECT_EQ(actual->imageSize(i), expected->imageSize(i));
        EXPECT_EQ(actual->distCoeffs(i).total(), expected->distCoeffs(i).total());
    }
}

std::string writeToString(const Ptr<PinholeRigModel>& rig, const char* ext)
{
    FileStorage fs(ext, FileStorage::WRITE | FileStorage::MEMORY);
    rig->write(fs);
    return fs.releaseAndGetString();
}

TEST(StereoUncertainty_PinholeRigModel, writeReadRoundTripYaml)
{
    const Ptr<PinholeRigModel> rig = ioRig();
    const std::string text = writeToString(rig, ".yml");
    FileStorage fs(text, FileStorage::READ | FileStorage::MEMORY);
    // The layout the io helper relies on.
    EXPECT_EQ((String)fs["model"], "pinhole_rig");
    ASSERT_TRUE(fs["views"].isSeq());
    ASSERT_EQ(fs["views"].size(), 3u);
    const FileNode v2 = fs["views"][2];
    EXPECT_EQ((int)v2["image_width"], 1600);
    EXPECT_EQ((int)v2["image_height"], 1200);
    Mat A, D, R, t;
    v2["camera_matrix"] >> A;
    v2["distortion_coefficients"] >> D;
    v2["rotation"] >> R;
    v2["translation"] >> t;
    EXPECT_EQ(A.size(), Size(3, 3));
    EXPECT_EQ(D.size(), Size(14, 1));
    EXPECT_EQ(R.size(), Size(3, 3));
    EXPECT_EQ(t.size(), Size(1, 3));
    EXPECT_EQ((int)fs["views"][0]["image_width"], 0);  // unknown size
    const Ptr<PinholeRigModel> back = PinholeRigModel::create();
    back->read(fs.root());
    expectSameRig(rig, back);
}

TEST(StereoUncertainty_PinholeRigModel, writeReadRoundTripJson)
{
    const Ptr<PinholeRigModel> rig = ioRig();
    const std::string text = writeToString(rig, ".json");
    EXPECT_NE(text.find("\"model\": \"pinhole_rig\""), std::string::npos) << text;
    FileStorage fs(text, FileStorage::READ | FileStorage::MEMORY);
    const Ptr<PinholeRigModel> back = PinholeRigModel::create();
    back->read(fs.root());
    expectSameRig(rig, back);
}

TEST(StereoUncertainty_PinholeRigModel, saveWritesTheModuleFormatAtTheRoot)
{
    const Ptr<PinholeRigModel> rig = ioRig();
    const std::string file = cv::tempfile(".yml");
    rig->save(file);
    FileStorage fs(file, FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    EXPECT_EQ((String)fs["model"], "pinhole_rig");
    const Ptr<PinholeRigModel> back = PinholeRigModel::create();
    back->read(fs.root());
    fs.release();
    std::remove(file.c_str());
    expectSameRig(rig, back);
}

/** Reads a YAML text (its root) into a fresh rig. */
Ptr<PinholeRigModel> readYaml(const std::string& text)
{
    FileStorage fs(text, FileStorage::READ | FileStorage::MEMORY | FileStorage::FORMAT_YAML);
    const Ptr<PinholeRigModel> rig = PinholeRigModel::create();
    rig->read(fs.root());
    return rig;
}

const char* const kViewYaml =
    "  - image_width: 640\n"
    "    image_height: 480\n"
    "    camera_matrix: !!opencv-matrix\n"
    "      rows: 3\n      cols: 3\n      dt: d\n      data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n"
    "    distortion_coefficients: !!opencv-matrix\n"
    "      rows: 1\n      cols: 4\n      dt: d\n      data: [ 0.05, 0., 0., 0. ]\n"
    "    rotation_vector: [ 0., 0.1, 0. ]\n"
    "    translation: [ -100., 0., 0. ]\n";

TEST(StereoUncertainty_PinholeRigModel, readAcceptsRotationVectorAndPlainSequences)
{
    const Ptr<PinholeRigModel> rig =
        readYaml(std::string("%YAML:1.0\n---\nmodel: pinhole_rig\nviews:\n") + kViewYaml +
                 "  - camera_matrix: [ 400., 0., 300., 0., 400., 200., 0., 0., 1. ]\n"
                 "    rotation: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n"
                 "    translation: [ 0., 0., 0. ]\n");
    ASSERT_EQ(rig->numViews(), 2);
    EXPECT_EQ(rig->imageSize(0), Size(640, 480));
    EXPECT_EQ(rig->imageSize(1), Size());              // absent: unknown
    EXPECT_TRUE(rig->distCoeffs(1).empty());           // absent: none
    EXPECT_EQ(rig->numParams(), (11 + 4) + 11);
    Mat k;
    rig->getParams(k);
    EXPECT_EQ(k.at<double>(15 + 0), 400);              // view1.fx
    EXPECT_EQ(k.at<double>(5 + 4 + 1), 0.1);           // view0.ry
    EXPECT_EQ(k.at<double>(5 + 4 + 3), -100);          // view0.tx
}

TEST(StereoUncertainty_PinholeRigModel, readNamesTheOffendingNode)
{
    const std::string head = std::string("%YAML:1.0\n---\nmodel: pinhole_rig\nviews:\n") + kViewYaml;
    EXPECT_TRUE(throwsNaming(
        [&] {
            readYaml(head + "  - camera_matrix: !!opencv-matrix\n"
                            "      rows: 2\n      cols: 3\n      dt: d\n      data: [ 1., 0., 0., 0., 1., 0. ]\n"
                            "    rotation_vector: [ 0., 0., 0. ]\n    translation: [ 0., 0., 0. ]\n");
        },
        "node 'views[1].camera_matrix' must be a 3x3 CV_64F matrix, got 2x3 CV_64F"));
    EXPECT_TRUE(throwsNaming(
        [&] {
            readYaml(head + "  - camera_matrix: [ 400., 0., 300., 0., 400., 200., 0., 0., 1. ]\n"
                            "    distortion_coefficients: [ 0.1, 0., 0., 0., 0., 0. ]\n"
                            "    rotation_vector: [ 0., 0., 0. ]\n    translation: [ 0., 0., 0. ]\n");
        },
        "node 'views[1].distortion_coefficients' must have 0, 4, 5, 8, 12 or 14 coefficients"));
    EXPECT_TRUE(throwsNaming(
        [&] {
            readYaml(head + "  - camera_matrix: [ 400., 0., 300., 0., 400., 200., 0., 0., 1. ]\n"
                            "    rotation: [ 1., 0., 0., 0., 1., 0., 0., 0., 1.1 ]\n    translation: [ 0., 0., 0. ]\n");
        },
        "node 'views[1].rotation' must be a rotation matrix to 1e-6"));
    EXPECT_TRUE(throwsNaming(
        [&] {
            readYaml(head + "  - camera_matrix: [ 400., 0., 300., 0., 400., 200., 0., 0., 1. ]\n"
                            "    rotation_vector: [ 0., 0., 0. ]\n");
        },
        "missing node 'views[1].translation'"));
    EXPECT_TRUE(throwsNaming(
        [&] {
            readYaml(head + "  - camera_matrix: [ 400., 0., 300., 0., 400., 200., 0., 0., 1. ]\n"
                            "    translation: [ 0., 0., 0. ]\n");
        },
        "missing node 'views[1].rotation' (expected a 3x3 CV_64F rotation matrix, or 'views[1].rotation_vector'"));
    EXPECT_TRUE(throwsNaming(
        [&] {
            readYaml(head + "  - image_width: 12.5\n    camera_matrix: [ 400., 0., 300., 0., 400., 200., 0., 0., 1. ]\n"
                            "    rotation_vector: [ 0., 0., 0. ]\n    translation: [ 0., 0., 0. ]\n");
        },
        "node 'views[1].image_width' must be an integer, got the number 12.5"));
}

TEST(StereoUncertainty_PinholeRigModel, readRejectsOtherModelsAndMissingViews)
{
    EXPECT_TRUE(throwsNaming([] { readYaml("%YAML:1.0\n---\nmodel: prism\nviews: []\n"); },
                             "node 'model' must be the string \"pinhole_rig\", got the string \"prism\""));
    EXPECT_TRUE(throwsNaming([] { readYaml("%YAML:1.0\n---\nviews: []\n"); },
                             "missing node 'model' (expected the string \"pinhole_rig\")"));
    EXPECT_TRUE(throwsNaming([] { readYaml("%YAML:1.0\n---\nmodel: pinhole_rig\nviews: 3\n"); },
                             "node 'views' must be a non-empty sequence of maps (one per view), got the integer 3"));
}

TEST(StereoUncertainty_PinholeRigModel, failedReadLeavesTheModelUnchanged)
{
    const Ptr<PinholeRigModel> rig = ioRig();
    Mat before, after;
    rig->getParams(before);
    FileStorage fs(std::string("%YAML:1.0\n---\nmodel: pinhole_rig\nviews:\n") + kViewYaml + "  - 7\n",
                   FileStorage::READ | FileStorage::MEMORY | FileStorage::FORMAT_YAML);
    EXPECT_TRUE(throwsNaming([&] { rig->read(fs.root()); }, "node 'views[1]' must be a map"));
    ASSERT_EQ(rig->numViews(), 3);
    rig->getParams(after);
    EXPECT_EQ(cv::norm(before, after, NORM_INF), 0);
}

}  // namespace
}  // namespace opencv_test
