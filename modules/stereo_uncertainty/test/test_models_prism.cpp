// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// PrismModel: the ray-tracing endoscope. The expected figures of the canonical endoscope are the derived
// figures of the project's specification (shared/spec/prism-model.md), each checked to the precision it is
// quoted with; everything else is checked against an independent computation (scalar Snell's law, central
// finite differences, the other direction of the map).
#include "test_precomp.hpp"

#include <algorithm>
#include <climits>
#include <cstdio>
#include <cstdlib>

#include "opencv2/core/utility.hpp"

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;
using su_test::throwsNaming;

const double kDeg = CV_PI / 180;

// The spec's working volume and common field of the two channels.
const double kZNear = 10, kZFar = 40;  // mm

// Round trips: the spec's requirement for the forward map (a ray through the point to 1e-9 mm, the pixel
// back to 1e-9 px).
const double kRoundTripMm = 1e-9;
const double kRoundTripPx = 1e-9;

// Closed-form comparisons of rays: a few tens of double operations on mm-sized values (|c| < 3 mm),
// rounding 1e-16 each: 1e-13 with margin.
const double kClosedFormTol = 1e-12;

/* Finite-difference checks: central differences with step h = 1e-6 max(1, |x_j|) (su_test::numericJacobian)
have a truncation error h^2 |f'''| / 6 ~ 1e-12 relative and a rounding error eps |f| / h ~ 1e-9 of the row's
scale (|f| up to 2000 px or 40 mm); the forward map's convergence noise (~1e-12 px) adds 1e-12 / h = 1e-6 px
per unit of the parameter, i.e. below 1e-8 of the row scale (derivatives of order 100-1e6). 1e-6 relative
to the row maximum leaves a margin of 100 over the largest of these. */
const double kJacobianRelTol = 1e-6;
const double kJacobianAbsTol = 1e-9;

Ptr<PrismModel> canonical() { return PrismModel::create(); }

// A non-canonical geometry in which every parameter has a non-trivial derivative (skew, k2, tilted planes
// in both angles, a rigid transform).
PrismModel::Geometry perturbedGeometry()
{
    PrismModel::Geometry g;
    g.fx = 915; g.fy = 905; g.cx = 955; g.cy = 545; g.skew = 0.5;
    g.k1 = 0.045; g.k2 = -0.01; g.glassIndex = 1.55;
    g.view0Plane1Normal = normalize(Vec3d(0.02, -0.01, 1));
    g.view0Plane1Offset = 0.75 * g.view0Plane1Normal[2];
    g.view1Plane1Normal = normalize(Vec3d(-0.01, 0.015, 1));
    g.view1Plane1Offset = 0.82 * g.view1Plane1Normal[2];
    g.view0Plane2Normal = normalize(Vec3d(-std::tan(36 * kDeg), 0.03, 1));
    g.view0Plane2Offset = g.view0Plane2Normal.dot(Vec3d(0.05, 0, 2.25));
    g.view1Plane2Normal = normalize(Vec3d(std::tan(37 * kDeg), -0.02, 1));
    g.view1Plane2Offset = g.view1Plane2Normal.dot(Vec3d(0.05, 0, 2.35));
    g.lensFromWorldRotation = Vec3d(0.01, -0.02, 0.03);
    g.lensFromWorldTranslation = Vec3d(0.1, -0.2, 0.3);
    return g;
}

double angleDeg(const Vec3d& a, const Vec3d& b)
{
    return std::acos(std::max(-1.0, std::min(1.0, a.dot(b) / (cv::norm(a) * cv::norm(b))))) / kDeg;
}

double distanceToRay(const Vec3d& x, const Ray& r)
{
    const Vec3d d = x - r.c;
    return cv::norm(d - r.v * r.v.dot(d));
}


// Least-squares point closest to a set of rays, and the rms distance of the rays from it.
void leastSquaresCentre(const std::vector<Ray>& rays, Vec3d& centre, double& rmsMiss)
{
    Matx33d A = Matx33d::zeros();
    Vec3d b(0, 0, 0);
    for (const Ray& r : rays)
    {
        const Matx33d P = Matx33d::eye() - r.v * r.v.t();
        A += P;
        b += P * r.c;
    }
    centre = A.solve(b, DECOMP_CHOLESKY);
    double ss = 0;
    for (const Ray& r : rays)
        ss += std::pow(distanceToRay(centre, r), 2);
    rmsMiss = std::sqrt(ss / rays.size());
}

// ---- the canonical endoscope -----------------------------------------------------------------------------

TEST(StereoUncertainty_PrismModel, canonicalParameters)
{
    Ptr<PrismModel> m = canonical();
    EXPECT_EQ(2, m->numViews());
    EXPECT_EQ(Size(1920, 1080), m->imageSize(0));
    EXPECT_EQ(Size(1920, 1080), m->imageSize(1));
    EXPECT_FALSE(m->hasExplicitForward());
    EXPECT_EQ(String("StereoUncertainty.PrismModel"), m->getDefaultName());
    ASSERT_EQ(26, m->numParams());
    const std::vector<String> names = m->paramNames();
    ASSERT_EQ(26u, names.size());
    EXPECT_EQ(String("fx"), names[0]);
    EXPECT_EQ(String("skew"), names[4]);
    EXPECT_EQ(String("n_g"), names[7]);
    EXPECT_EQ(String("plane1.view0.angle_x"), names[8]);
    EXPECT_EQ(String("plane1.view1.d"), names[13]);
    EXPECT_EQ(String("plane2.view0.angle_x"), names[14]);
    EXPECT_EQ(String("plane2.view1.angle_y"), names[18]);
    EXPECT_EQ(String("lensFromWorld.rx"), names[20]);
    EXPECT_EQ(String("lensFromWorld.tz"), names[25]);

    Mat k;
    m->getParams(k);
    ASSERT_EQ(26, k.rows);
    const double expected[26] = { 910, 910, 960, 540, 0, 0.05, 0, 1.5168,
                                  0, 0, 0.8, 0, 0, 0.8,
                                  -38 * kDeg, 0, 2.3 * std::cos(38 * kDeg), 38 * kDeg, 0, 2.3 * std::cos(38 * kDeg),
                                  0, 0, 0, 0, 0, 0 };
    for (int i = 0; i < 26; ++i)
        EXPECT_NEAR(expected[i], k.at<double>(i), 1e-15 * std::max(1.0, std::abs(expected[i]))) << names[i];
}

// Along v = cy the trace stays in the xz plane, where the vector Snell law reduces to the scalar one:
// an independent check of steps 1-5.
TEST(StereoUncertainty_PrismModel, horizontalRayFollowsScalarSnellLaw)
{
    Ptr<PrismModel> m = canonical();
    const double ng = 1.5168, tilt = 38 * kDeg;
    for (int view = 0; view < 2; ++view)
        for (double u : { 0.0, 200.0, 480.0, 700.0, 959.0, 960.0, 1100.0, 1500.0, 1919.0 })
        {
            if ((view == 0) != (u < 960))
                continue;
            const double sign = view == 0 ? -1 : 1;  // plane 2's normal leans to -x for view 0
            const double xd = (u - 960) / 910, xu = xd * (1 + 0.05 * xd * xd);
            const double th0 = std::atan(xu);
            const double th1 = std::asin(std::sin(th0) / ng);  // in the glass
            const double beta = std::asin(ng * std::sin(th1 - sign * tilt));
            const double th2 = sign * tilt + beta;  // in air
            const Vec3d p1(0.8 * xu, 0, 0.8);
            // plane 2: z = 2.3 - sign * x tan(tilt)
            const double s = (2.3 - sign * p1[0] * std::tan(tilt) - p1[2]) /
                             (std::cos(th1) + sign * std::sin(th1) * std::tan(tilt));
            const Vec3d c = p1 + s * Vec3d(std::sin(th1), 0, std::cos(th1));
            const Vec3d v(std::sin(th2), 0, std::cos(th2));
            Ray ray;
            ASSERT_EQ(STATUS_OK, m->backprojectPoint(view, Vec2d(u, 540), ray)) << "u " << u;
            EXPECT_LE(cv::norm(ray.c - c), kClosedFormTol) << "view " << view << " u " << u;
            EXPECT_LE(cv::norm(ray.v - v), kClosedFormTol) << "view " << view << " u " << u;
        }
}

TEST(StereoUncertainty_PrismModel, canonicalModelIsMirrorSymmetric)
{
    // cx = u_split = 960 and the planes are mirror images in x: pixel (u, v) of view 0 and (1920 - u, v)
    // of view 1 give mirrored rays.
    Ptr<PrismModel> m = canonical();
    RNG rng(7);
    for (int i = 0; i < 200; ++i)
    {
        const double u = rng.uniform(0.0, 959.0), v = rng.uniform(0.0, 1079.0);
        Ray a, b;
        const int sa = m->backprojectPoint(0, Vec2d(u, v), a), sb = m->backprojectPoint(1, Vec2d(1920 - u, v), b);
        ASSERT_EQ(sa, sb);
        if (sa != STATUS_OK)
            continue;
        EXPECT_LE(cv::norm(a.c - Vec3d(-b.c[0], b.c[1], b.c[2])), kClosedFormTol);
        EXPECT_LE(cv::norm(a.v - Vec3d(-b.v[0], b.v[1], b.v[2])), kClosedFormTol);
    }
}

TEST(StereoUncertainty_PrismModel, fieldOfViewMatchesSpec)
{
    // Spec: edge-to-edge field of channel 1 (u from -0.5 to 960 along v = 540, v from -0.5 to 1079.5 along
    // u = 480; channel 2 mirrored about the split) about 55.9 x 56.5 deg, the exit rays along v = 540
    // spanning about -24.9 ... +31.0 deg from the z axis. Checked to 0.5 deg.
    const double kFovTolDeg = 0.5;
    Ptr<PrismModel> m = canonical();
    const double uEdge[2][2] = { { -0.5, 960 - 1e-9 }, { 960, 1920.5 } };
    const double uMid[2] = { 480, 1440 };
    const double spanDeg[2][2] = { { -24.9, 31.0 }, { -31.0, 24.9 } };
    for (int view = 0; view < 2; ++view)
    {
        Ray l, r, t, b;
        ASSERT_EQ(STATUS_OK, m->backprojectPoint(view, Vec2d(uEdge[view][0], 540), l));
        ASSERT_EQ(STATUS_OK, m->backprojectPoint(view, Vec2d(uEdge[view][1], 540), r));
        ASSERT_EQ(STATUS_OK, m->backprojectPoint(view, Vec2d(uMid[view], -0.5), t));
        ASSERT_EQ(STATUS_OK, m->backprojectPoint(view, Vec2d(uMid[view], 1079.5), b));
        EXPECT_NEAR(55.9, angleDeg(l.v, r.v), kFovTolDeg) << "view " << view;
        EXPECT_NEAR(56.5, angleDeg(t.v, b.v), kFovTolDeg) << "view " << view;
        EXPECT_NEAR(spanDeg[view][0], std::atan2(l.v[0], l.v[2]) / kDeg, kFovTolDeg) << "view " << view;
        EXPECT_NEAR(spanDeg[view][1], std::atan2(r.v[0], r.v[2]) / kDeg, kFovTolDeg) << "view " << view;
    }
}

TEST(StereoUncertainty_PrismModel, imageOfAxisPointMatchesSpec)
{
    // Spec: (0, 0, 25) images at u = 623.94 (channel 1) and 1296.06 (channel 2), v = 540; checked to 1 px.
    // v = 540 exactly by the symmetry y -> -y of the canonical model (cy = 540): to the ray-aiming precision.
    const double kSpecPixelTol = 1;
    Ptr<PrismModel> m = canonical();
    const double expectedU[2] = { 623.94, 1296.06 };
    for (int view = 0; view < 2; ++view)
    {
        Vec2d p;
        ASSERT_EQ(STATUS_OK, m->projectPoint(view, Vec3d(0, 0, 25), p));
        EXPECT_NEAR(expectedU[view], p[0], kSpecPixelTol);
        EXPECT_NEAR(540, p[1], kRoundTripPx);
        EXPECT_TRUE(m->isInImage(view, Point2d(p[0], p[1])));
    }
}

TEST(StereoUncertainty_PrismModel, virtualCentresMatchSpec)
{
    // Spec: the least-squares virtual centres of the channels' rays at (-/+0.712, 0, 0.51) mm, 1.424 mm apart
    // (checked to 2%), the rays missing their centre by 0.16 mm rms; the field-of-view bisectors crossing the
    // axis near z = 14 mm. All the valid pixels of each half, at full resolution. Tolerances: twice the
    // rounding of the quoted figure (0.712 -> 1e-3, 0.51 -> 0.01, 0.16 -> 0.01), 1 mm for "near 14 mm".
    const double kCentreXTol = 1e-3, kCentreZTol = 0.01, kMissTol = 0.01, kBaselineRelTol = 0.02, kBisectorTol = 1;
    Ptr<PrismModel> m = canonical();
    Vec3d centre[2];
    for (int view = 0; view < 2; ++view)
    {
        std::vector<Ray> rays;
        rays.reserve(960 * 1080);
        for (int v = 0; v < 1080; ++v)
            for (int u = view * 960; u < (view + 1) * 960; ++u)
            {
                Ray r;
                if (m->backprojectPoint(view, Vec2d(u, v), r) == STATUS_OK)
                    rays.push_back(r);
            }
        double rms = 0;
        leastSquaresCentre(rays, centre[view], rms);
        EXPECT_NEAR(view == 0 ? -0.712 : 0.712, centre[view][0], kCentreXTol) << "view " << view;
        EXPECT_NEAR(0, centre[view][1], kCentreXTol) << "view " << view;
        EXPECT_NEAR(0.51, centre[view][2], kCentreZTol) << "view " << view;
        EXPECT_NEAR(0.16, rms, kMissTol) << "view " << view;
    }
    EXPECT_NEAR(1.424, cv::norm(centre[0] - centre[1]), kBaselineRelTol * 1.424);

    // Bisector of channel 1's horizontal field, from its virtual centre, crosses x = 0 at:
    Ray l, r;
    ASSERT_EQ(STATUS_OK, m->backprojectPoint(0, Vec2d(-0.5, 540), l));
    ASSERT_EQ(STATUS_OK, m->backprojectPoint(0, Vec2d(960 - 1e-9, 540), r));
    const Vec3d bis = l.v + r.v;
    EXPECT_NEAR(14, centre[0][2] - centre[0][0] * bis[2] / bis[0], kBisectorTol);
}

TEST(StereoUncertainty_PrismModel, totalInternalReflectionRegionMatchesSpec)
{
    // Spec: on the full-resolution grid about 4 600 pixels are totally internally reflected at plane 2, all
    // in columns 932-988 near the split, rows 0-82 and 998-1079; every other pixel has a ray. The count is
    // quoted to two significant figures (+-50); the bounds of the region to +-2 px.
    const int kSpecTirCount = 4600, kTirCountTol = 50, kBoundTol = 2;
    Ptr<PrismModel> m = canonical();
    int count = 0, other = 0, uMin = INT_MAX, uMax = INT_MIN, topMax = INT_MIN, bottomMin = INT_MAX;
    for (int v = 0; v < 1080; ++v)
        for (int u = 0; u < 1920; ++u)
        {
            Ray r;
            const int st = m->backprojectPoint(u < 960 ? 0 : 1, Vec2d(u, v), r);
            if (st == STATUS_TOTAL_INTERNAL_REFLECTION)
            {
                ++count;
                uMin = std::min(uMin, u);
                uMax = std::max(uMax, u);
                if (v < 540) topMax = std::max(topMax, v);
                else bottomMin = std::min(bottomMin, v);
            }
            else if (st != STATUS_OK)
                ++other;
        }
    EXPECT_EQ(0, other);
    EXPECT_NEAR(kSpecTirCount, count, kTirCountTol);
    EXPECT_NEAR(932, uMin, kBoundTol);
    EXPECT_NEAR(988, uMax, kBoundTol);
    EXPECT_NEAR(82, topMax, kBoundTol);
    EXPECT_NEAR(998, bottomMin, kBoundTol);
}

// ---- round trips -----------------------------------------------------------------------------------------

TEST(StereoUncertainty_PrismModel, projectThenBackprojectPassesThroughPoint)
{
    // A grid filling the working volume z = 10..40 mm inside both channels' common field (|x| <= 0.42 z,
    // |y| <= 0.45 z: inside the spec's fields, -24.9..+31 deg horizontally from centres 1.42 mm apart and
    // +-28 deg vertically). Every point is imaged by both views, inside the image.
    Ptr<PrismModel> m = canonical();
    int n = 0;
    for (double z = kZNear; z <= kZFar + 1e-9; z += 2.5)
        for (int i = -5; i <= 5; ++i)
            for (int j = -5; j <= 5; ++j)
            {
                const Vec3d X(0.42 * z * i / 5, 0.45 * z * j / 5, z);
                for (int view = 0; view < 2; ++view)
                {
                    Vec2d p;
                    ASSERT_EQ(STATUS_OK, m->projectPoint(view, X, p)) << "view " << view << " X " << X;
                    EXPECT_TRUE(m->isInImage(view, Point2d(p[0], p[1]))) << "view " << view << " X " << X << " p " << p;
                    Ray r;
                    ASSERT_EQ(STATUS_OK, m->backprojectPoint(view, p, r));
                    EXPECT_LE(distanceToRay(X, r), kRoundTripMm) << "view " << view << " X " << X;
                    EXPECT_GT(r.v.dot(X - r.c), 0) << "the point must lie ahead of the exit point";
                    ++n;
                }
            }
    EXPECT_EQ(2 * 13 * 11 * 11, n);

    // The same through a non-canonical model (rigid transform, tilted planes, skew).
    Ptr<PrismModel> mp = PrismModel::create(perturbedGeometry());
    RNG rng(11);
    for (int i = 0; i < 500; ++i)
    {
        const double z = rng.uniform(kZNear, kZFar);
        // In sequence (second first, the order g++ evaluated the former arguments in): the same with any compiler.
        const double yz = rng.uniform(-0.35, 0.35), xz = rng.uniform(-0.35, 0.35);
        const Vec3d X(xz * z, yz * z, z);
        for (int view = 0; view < 2; ++view)
        {
            Vec2d p;
            ASSERT_EQ(STATUS_OK, mp->projectPoint(view, X, p)) << "view " << view << " X " << X;
            Ray r;
            ASSERT_EQ(STATUS_OK, mp->backprojectPoint(view, p, r));
            EXPECT_LE(distanceToRay(X, r), kRoundTripMm) << "view " << view << " X " << X;
        }
    }
}

TEST(StereoUncertainty_PrismModel, backprojectThenProjectIsIdentity)
{
    // Every 8th pixel of both halves: each valid pixel's ray, taken at a depth in the working volume, projects
    // back to the pixel; the invalid ones are exactly the totally reflected corners near the split.
    Ptr<PrismModel> m = canonical();
    int valid = 0, tir = 0;
    for (int v = 0; v < 1080; v += 8)
        for (int u = 0; u < 1920; u += 8)
        {
            const int view = u < 960 ? 0 : 1;
            Ray r;
            const int st = m->backprojectPoint(view, Vec2d(u, v), r);
            if (st == STATUS_TOTAL_INTERNAL_REFLECTION)
            {
                ++tir;
                EXPECT_TRUE(u >= 930 && u <= 990 && (v <= 84 || v >= 996)) << "TIR at " << u << ", " << v;
                continue;
            }
            ASSERT_EQ(STATUS_OK, st) << "pixel " << u << ", " << v;
            const double z = kZNear + (kZFar - kZNear) * ((u / 8 + v / 8) % 7) / 6.0;
            const Vec3d X = r.c + r.v * ((z - r.c[2]) / r.v[2]);
            Vec2d p;
            ASSERT_EQ(STATUS_OK, m->projectPoint(view, X, p)) << "pixel " << u << ", " << v;
            EXPECT_LE(cv::norm(p - Vec2d(u, v)), kRoundTripPx) << "pixel " << u << ", " << v << " depth " << z;
            ++valid;
        }
    EXPECT_GT(tir, 0);
    EXPECT_EQ(240 * 135, valid + tir);
}

TEST(StereoUncertainty_PrismModel, lensFromWorldMapsWorldToLens)
{
    // x_lens = R x_world + t: the model with E images a world point where the canonical one images R X + t,
    // and its rays are the canonical rays mapped by E^-1.
    PrismModel::Geometry g;
    g.lensFromWorldRotation = Vec3d(0.02, -0.05, 0.1);
    g.lensFromWorldTranslation = Vec3d(1, -2, 3);
    Ptr<PrismModel> me = PrismModel::create(g), m = canonical();
    Matx33d R;
    Rodrigues(g.lensFromWorldRotation, R);
    const Vec3d t = g.lensFromWorldTranslation;
    const Vec3d X(1, 2, 20);
    for (int view = 0; view < 2; ++view)
    {
        Vec2d pe, p;
        ASSERT_EQ(STATUS_OK, me->projectPoint(view, X, pe));
        ASSERT_EQ(STATUS_OK, m->projectPoint(view, R * X + t, p));
        EXPECT_LE(cv::norm(pe - p), kRoundTripPx);
        Ray re, r;
        ASSERT_EQ(STATUS_OK, me->backprojectPoint(view, p, re));
        ASSERT_EQ(STATUS_OK, m->backprojectPoint(view, p, r));
        EXPECT_LE(cv::norm(re.c - R.t() * (r.c - t)), kClosedFormTol * 10);
        EXPECT_LE(cv::norm(re.v - R.t() * r.v), kClosedFormTol);
    }
}

// ---- Jacobians -------------------------------------------------------------------------------------------

Mat rayVector(const Ray& r) { return (Mat_<double>(6, 1) << r.c[0], r.c[1], r.c[2], r.v[0], r.v[1], r.v[2]); }

// Pixels of both halves away from the totally reflected corners.
std::vector<std::pair<int, Vec2d> > jacobianPixels()
{
    return { { 0, Vec2d(10, 20) }, { 0, Vec2d(480.3, 540.7) }, { 0, Vec2d(900, 1000) }, { 0, Vec2d(950, 540) },
             { 1, Vec2d(965, 530) }, { 1, Vec2d(1440.2, 300.1) }, { 1, Vec2d(1910, 1070) } };
}

void checkBackprojectJacobians(const PrismModel::Geometry& geometry)
{
    Ptr<PrismModel> m = PrismModel::create(geometry);
    const int np = m->numParams();
    Mat k0;
    m->getParams(k0);
    for (const auto& vp : jacobianPixels())
    {
        const int view = vp.first;
        const Vec2d p0 = vp.second;
        Ray ray;
        Matx<double, 6, 2> dImage;
        std::vector<double> dParams(6 * np);
        ASSERT_EQ(STATUS_OK, m->backprojectPoint(view, p0, ray, &dImage, dParams.data()));
        // The value does not depend on whether Jacobians are asked for.
        Ray plain;
        ASSERT_EQ(STATUS_OK, m->backprojectPoint(view, p0, plain));
        EXPECT_EQ(ray.c, plain.c);
        EXPECT_EQ(ray.v, plain.v);

        const Mat numImage = su_test::numericJacobian(
            [&](const Mat& x, Mat& y) {
                Ray r;
                if (m->backprojectPoint(view, Vec2d(x.at<double>(0), x.at<double>(1)), r) != STATUS_OK) return false;
                y = rayVector(r);
                return true;
            },
            (Mat_<double>(2, 1) << p0[0], p0[1]));
        EXPECT_TRUE(su_test::jacobianNear(Mat(dImage), numImage, kJacobianRelTol, kJacobianAbsTol))
            << "view " << view << " pixel " << p0;

        const Mat numParams = su_test::numericJacobian(
            [&](const Mat& k, Mat& y) {
                Ray r;
                if (m->withParams(k)->backprojectPoint(view, p0, r) != STATUS_OK) return false;
                y = rayVector(r);
                return true;
            },
            k0);
        EXPECT_TRUE(su_test::jacobianNear(Mat(6, np, CV_64F, dParams.data()), numParams, kJacobianRelTol,
                                          kJacobianAbsTol))
            << "view " << view << " pixel " << p0;
    }
}

TEST(StereoUncertainty_PrismModel, backprojectJacobiansCanonical) { checkBackprojectJacobians(PrismModel::Geometry()); }

TEST(StereoUncertainty_PrismModel, backprojectJacobiansPerturbed) { checkBackprojectJacobians(perturbedGeometry()); }

void checkProjectJacobians(const PrismModel::Geometry& geometry)
{
    Ptr<PrismModel> m = PrismModel::create(geometry);
    const int np = m->numParams();
    Mat k0;
    m->getParams(k0);
    const Vec3d points[] = { Vec3d(0, 0, 25), Vec3d(-4, 3, 10), Vec3d(6, -8, 30), Vec3d(12, 15, 40) };
    for (const Vec3d& X : points)
        for (int view = 0; view < 2; ++view)
        {
            Vec2d p;
            Matx23d dPoint;
            std::vector<double> dParams(2 * np);
            ASSERT_EQ(STATUS_OK, m->projectPoint(view, X, p, &dPoint, dParams.data())) << X;
            Vec2d plain;
            ASSERT_EQ(STATUS_OK, m->projectPoint(view, X, plain));
            EXPECT_EQ(p, plain);

            const Mat numPoint = su_test::numericJacobian(
                [&](const Mat& x, Mat& y) {
                    Vec2d q;
                    if (m->projectPoint(view, Vec3d(x.at<double>(0), x.at<double>(1), x.at<double>(2)), q) != STATUS_OK)
                        return false;
                    y = (Mat_<double>(2, 1) << q[0], q[1]);
                    return true;
                },
                (Mat_<double>(3, 1) << X[0], X[1], X[2]));
            EXPECT_TRUE(su_test::jacobianNear(Mat(dPoint), numPoint, kJacobianRelTol, kJacobianAbsTol))
                << "view " << view << " X " << X;

            const Mat numParams = su_test::numericJacobian(
                [&](const Mat& k, Mat& y) {
                    Vec2d q;
                    if (m->withParams(k)->projectPoint(view, X, q) != STATUS_OK) return false;
                    y = (Mat_<double>(2, 1) << q[0], q[1]);
                    return true;
                },
                k0);
            EXPECT_TRUE(su_test::jacobianNear(Mat(2, np, CV_64F, dParams.data()), numParams, kJacobianRelTol,
                                              kJacobianAbsTol))
                << "view " << view << " X " << X;
        }
}

TEST(StereoUncertainty_PrismModel, projectJacobiansCanonical) { checkProjectJacobians(PrismModel::Geometry()); }

TEST(StereoUncertainty_PrismModel, projectJacobiansPerturbed) { checkProjectJacobians(perturbedGeometry()); }

TEST(StereoUncertainty_PrismModel, batchCallsMatchThePointCalls)
{
    Ptr<PrismModel> m = PrismModel::create(perturbedGeometry());
    const std::vector<Point3d> X = { Point3d(0, 0, 25), Point3d(-4, 3, 10), Point3d(0, 0, -5), Point3d(6, -8, 30) };
    Mat p, st, dX, dK;
    m->project(1, X, p, st, dX, dK);
    ASSERT_EQ(4, p.rows);
    for (int i = 0; i < 4; ++i)
    {
        Vec2d q;
        Matx23d jx;
        std::vector<double> jk(2 * 26);
        const int s = m->projectPoint(1, Vec3d(X[i]), q, &jx, jk.data());
        EXPECT_EQ(s, st.at<int>(i));
        if (s != STATUS_OK)
        {
            EXPECT_TRUE(std::isnan(p.at<double>(i, 0)) && std::isnan(p.at<double>(i, 1)));
            continue;
        }
        EXPECT_EQ(q[0], p.at<double>(i, 0));
        EXPECT_EQ(q[1], p.at<double>(i, 1));
        EXPECT_EQ(0, cv::norm(Mat(jx), dX.rowRange(2 * i, 2 * i + 2), NORM_INF));
        EXPECT_EQ(0, cv::norm(Mat(2, 26, CV_64F, jk.data()), dK.rowRange(2 * i, 2 * i + 2), NORM_INF));
    }
    EXPECT_EQ(STATUS_BEHIND_VIEW, st.at<int>(2));
}

// ---- degenerate cases ------------------------------------------------------------------------------------

TEST(StereoUncertainty_PrismModel, totalInternalReflection)
{
    Ptr<PrismModel> m = canonical();
    Ray r;
    // The corners near the split (spec: columns 932-988, rows 0-82 and 998-1079).
    EXPECT_EQ(STATUS_TOTAL_INTERNAL_REFLECTION, m->backprojectPoint(0, Vec2d(950, 10), r));
    EXPECT_EQ(STATUS_TOTAL_INTERNAL_REFLECTION, m->backprojectPoint(1, Vec2d(970, 1070), r));
    // In a batch: NaN and the status, the other points unaffected.
    Mat c, v, st;
    m->backproject(0, std::vector<Point2d>{ Point2d(950, 10), Point2d(480, 540) }, c, v, st);
    EXPECT_EQ(STATUS_TOTAL_INTERNAL_REFLECTION, st.at<int>(0));
    EXPECT_TRUE(std::isnan(c.at<double>(0, 0)) && std::isnan(v.at<double>(0, 2)));
    EXPECT_EQ(STATUS_OK, st.at<int>(1));
    // A point just in front of plane 2 of view 0, far to +x and y: only rays through the reflecting corner
    // could reach it, and ray aiming stops at the corner's edge.
    const double t = std::tan(38 * kDeg);
    Vec2d p;
    EXPECT_EQ(STATUS_TOTAL_INTERNAL_REFLECTION,
              m->projectPoint(0, Vec3d(20, 15, 2.3 + 20 * t + 0.05 / std::cos(38 * kDeg)), p));
}

TEST(StereoUncertainty_PrismModel, wrongChannel)
{
    Ptr<PrismModel> m = canonical();
    Ray r;
    EXPECT_EQ(STATUS_WRONG_CHANNEL, m->backprojectPoint(0, Vec2d(960, 540), r));  // the split column is view 1's
    EXPECT_EQ(STATUS_OK, m->backprojectPoint(1, Vec2d(960, 540), r));
    EXPECT_EQ(STATUS_WRONG_CHANNEL, m->backprojectPoint(1, Vec2d(959.9, 540), r));
    EXPECT_EQ(STATUS_WRONG_CHANNEL, m->backprojectPoint(0, Vec2d(1500, 100), r));
    EXPECT_FALSE(m->isInImage(0, Point2d(960, 540)));
    EXPECT_TRUE(m->isInImage(1, Point2d(960, 540)));
    EXPECT_TRUE(m->isInImage(0, Point2d(959.99, 540)));
    EXPECT_FALSE(m->isInImage(1, Point2d(959.99, 540)));
    // Points seen by one channel only: 33 deg to +x from view 0's virtual centre is beyond its field
    // (-24.9..+31 deg), and the pixel whose ray passes through the point lies past the split.
    Vec2d p;
    EXPECT_EQ(STATUS_WRONG_CHANNEL, m->projectPoint(0, Vec3d(5.5, 0, 10), p));
    EXPECT_EQ(STATUS_OK, m->projectPoint(1, Vec3d(5.5, 0, 10), p));
    EXPECT_EQ(STATUS_WRONG_CHANNEL, m->projectPoint(1, Vec3d(-5.5, 0, 10), p));
    EXPECT_EQ(STATUS_OK, m->projectPoint(0, Vec3d(-5.5, 0, 10), p));
}

TEST(StereoUncertainty_PrismModel, pointBehindView)
{
    Ptr<PrismModel> m = canonical();
    Vec2d p;
    for (int view = 0; view < 2; ++view)
    {
        EXPECT_EQ(STATUS_BEHIND_VIEW, m->projectPoint(view, Vec3d(0, 0, -5), p));   // behind the lens
        EXPECT_EQ(STATUS_BEHIND_VIEW, m->projectPoint(view, Vec3d(0, 0, 0.3), p));  // between lens and prism
        EXPECT_EQ(STATUS_BEHIND_VIEW, m->projectPoint(view, Vec3d(0, 0, 1.5), p));  // inside the prism
        EXPECT_EQ(STATUS_BEHIND_VIEW, m->projectPoint(view, Vec3d(view == 0 ? 20 : -20, 0, 10), p));  // behind plane 2
    }
}

TEST(StereoUncertainty_PrismModel, pointOutsideTheField)
{
    Ptr<PrismModel> m = canonical();
    Vec2d p;
    // Far beyond the sensor's edge: the rays that would reach it pass beyond the prism's edge (plane 2
    // would be met before plane 1): no pixel.
    EXPECT_EQ(STATUS_MISSED_SURFACE, m->projectPoint(0, Vec3d(-30, 0, 10), p));
    EXPECT_EQ(STATUS_MISSED_SURFACE, m->projectPoint(0, Vec3d(0, 40, 10), p));
    // Just beyond the sensor's edge: a valid pixel outside the image (the batch call says OUTSIDE_IMAGE).
    ASSERT_EQ(STATUS_OK, m->projectPoint(0, Vec3d(-8, 0, 10), p));
    EXPECT_FALSE(m->isInImage(0, Point2d(p[0], p[1])));
    EXPECT_LT(p[0], -0.5);
    Ray r;
    ASSERT_EQ(STATUS_OK, m->backprojectPoint(0, p, r));  // traced outside the sensor too
    EXPECT_LE(distanceToRay(Vec3d(-8, 0, 10), r), kRoundTripMm);
    Mat q, st;
    m->project(0, std::vector<Point3d>{ Point3d(-8, 0, 10), Point3d(-30, 0, 10) }, q, st);
    EXPECT_EQ(STATUS_OUTSIDE_IMAGE, st.at<int>(0));
    EXPECT_EQ(p[0], q.at<double>(0, 0));
    EXPECT_EQ(STATUS_MISSED_SURFACE, st.at<int>(1));
    EXPECT_TRUE(std::isnan(q.at<double>(1, 0)));
}

TEST(StereoUncertainty_PrismModel, missedSurface)
{
    Ptr<PrismModel> m = canonical();
    Ray r;
    // Far outside the sensor the ray crosses plane 1 beyond the prism's edge (x < -1.92 mm, where plane 2
    // lies below plane 1): plane 2 is behind it.
    EXPECT_EQ(STATUS_MISSED_SURFACE, m->backprojectPoint(0, Vec2d(-1000, 540), r));
    EXPECT_EQ(STATUS_MISSED_SURFACE, m->backprojectPoint(1, Vec2d(2920, 540), r));
    // A thin prism: plane 2 of view 0 through (0, 0, 1.2) meets plane 1 at x = -0.51 mm, inside the field of
    // view 0 (its left edge crosses plane 1 at x = -0.9 mm): those rays leave the glass past its edge.
    PrismModel::Geometry g;
    g.view0Plane2Offset = 1.2 * std::cos(38 * kDeg);
    Ptr<PrismModel> mg = PrismModel::create(g);
    EXPECT_EQ(STATUS_MISSED_SURFACE, mg->backprojectPoint(0, Vec2d(-0.5, 540), r));
}

TEST(StereoUncertainty_PrismModel, nonFiniteInput)
{
    Ptr<PrismModel> m = canonical();
    Ray r;
    Vec2d p;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(STATUS_INVALID_INPUT, m->backprojectPoint(0, Vec2d(nan, 5), r));
    EXPECT_EQ(STATUS_INVALID_INPUT, m->projectPoint(1, Vec3d(0, std::numeric_limits<double>::infinity(), 20), p));
}

// ---- misuse ----------------------------------------------------------------------------------------------

TEST(StereoUncertainty_PrismModel, invalidGeometryIsRejected)
{
    typedef PrismModel::Geometry G;
    auto with = [](void (*edit)(G&)) {
        G g;
        edit(g);
        return [g]() { PrismModel::create(g); };
    };
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.fx = 0; }), "fx"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.fy = -910; }), "fy"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.cx = std::numeric_limits<double>::quiet_NaN(); }), "cx"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.k2 = std::numeric_limits<double>::infinity(); }), "k2"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.glassIndex = 0.9; }), "glassIndex"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.imageSize = Size(0, 1080); }), "imageSize"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.uSplit = 1920; }), "uSplit"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.view0Plane1Normal = Vec3d(0, 0, 0); }), "view0Plane1Normal"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.view1Plane2Normal = Vec3d(0.1, 0, 1); }), "view1Plane2Normal"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.view1Plane1Normal = Vec3d(1, 0, 0); }), "view1Plane1Normal"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.view0Plane2Offset = std::numeric_limits<double>::quiet_NaN(); }),
                             "view0Plane2Offset"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.lensFromWorldTranslation = Vec3d(0, std::nan(""), 0); }),
                             "lensFromWorldTranslation"));
    // Planes that are not in the field: plane 1 behind the lens, plane 2 of view 1 in front of plane 1 (the
    // ray meets it first), plane 2 of view 0 so steep that the central ray is totally reflected.
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.view1Plane1Offset = -0.8; }), "view1Plane1"));
    EXPECT_TRUE(throwsNaming(with([](G& g) { g.view1Plane2Offset = 0.3; }), "view1Plane2"));
    EXPECT_TRUE(throwsNaming(with([](G& g) {
                                 g.view0Plane2Normal = Vec3d(-std::sin(60 * kDeg), 0, std::cos(60 * kDeg));
                                 g.view0Plane2Offset = 2.3 * std::cos(60 * kDeg);
                             }),
                             "view0Plane2"));
    // A normal given with n_z < 0 is the same plane with (n, d) flipped.
    G g;
    g.view0Plane1Normal = -g.view0Plane1Normal;
    g.view0Plane1Offset = -g.view0Plane1Offset;
    const G stored = PrismModel::create(g)->getGeometry();
    EXPECT_EQ(Vec3d(0, 0, 1), stored.view0Plane1Normal);
    EXPECT_EQ(0.8, stored.view0Plane1Offset);
}

TEST(StereoUncertainty_PrismModel, withParams)
{
    Ptr<PrismModel> m = PrismModel::create(perturbedGeometry());
    Mat k;
    m->getParams(k);
    Ptr<ImageFormationModel> same = m->withParams(k);
    Mat k2;
    same->getParams(k2);
    // The normals go through atan/tan: equal to rounding.
    EXPECT_LE(cv::norm(k, k2, NORM_INF), 1e-15);
    Ray a, b;
    ASSERT_EQ(STATUS_OK, m->backprojectPoint(0, Vec2d(300, 400), a));
    ASSERT_EQ(STATUS_OK, same->backprojectPoint(0, Vec2d(300, 400), b));
    EXPECT_LE(cv::norm(a.c - b.c) + cv::norm(a.v - b.v), kClosedFormTol);
    // Each entry does what its name says.
    Mat kg = k.clone();
    kg.at<double>(7) = 1.7;
    EXPECT_EQ(1.7, kg.at<double>(7));
    EXPECT_EQ(1.7, PrismModel::create(perturbedGeometry())->withParams(kg).dynamicCast<PrismModel>()->getGeometry().glassIndex);
    Mat ka = Mat::zeros(26, 1, CV_64F);
    PrismModel::create()->getParams(ka);
    ka.at<double>(17) = 40 * kDeg;  // plane2.view1.angle_x
    const Vec3d n = PrismModel::create()->withParams(ka).dynamicCast<PrismModel>()->getGeometry().view1Plane2Normal;
    EXPECT_LE(cv::norm(n - Vec3d(std::sin(40 * kDeg), 0, std::cos(40 * kDeg))), 1e-15);

    EXPECT_TRUE(throwsNaming([&] { m->withParams(Mat::zeros(25, 1, CV_64F)); }, "26"));
    Mat bad = k.clone();
    bad.at<double>(3) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(throwsNaming([&] { m->withParams(bad); }, "cy"));
    bad = k.clone();
    bad.at<double>(15) = CV_PI / 2;
    EXPECT_TRUE(throwsNaming([&] { m->withParams(bad); }, "plane2.view0.angle_y"));
    bad = k.clone();
    bad.at<double>(7) = 0.5;
    EXPECT_TRUE(throwsNaming([&] { m->withParams(bad); }, "n_g"));
    bad = k.clone();
    bad.at<double>(1) = 0;
    EXPECT_TRUE(throwsNaming([&] { m->withParams(bad); }, "fy"));
}

// ---- files -----------------------------------------------------------------------------------------------

void expectSameGeometry(const PrismModel::Geometry& a, const PrismModel::Geometry& b)
{
    EXPECT_EQ(a.imageSize, b.imageSize);
    EXPECT_EQ(a.fx, b.fx); EXPECT_EQ(a.fy, b.fy); EXPECT_EQ(a.cx, b.cx); EXPECT_EQ(a.cy, b.cy);
    EXPECT_EQ(a.skew, b.skew); EXPECT_EQ(a.k1, b.k1); EXPECT_EQ(a.k2, b.k2);
    EXPECT_EQ(a.uSplit, b.uSplit); EXPECT_EQ(a.glassIndex, b.glassIndex);
    EXPECT_EQ(a.view0Plane1Normal, b.view0Plane1Normal); EXPECT_EQ(a.view0Plane1Offset, b.view0Plane1Offset);
    EXPECT_EQ(a.view0Plane2Normal, b.view0Plane2Normal); EXPECT_EQ(a.view0Plane2Offset, b.view0Plane2Offset);
    EXPECT_EQ(a.view1Plane1Normal, b.view1Plane1Normal); EXPECT_EQ(a.view1Plane1Offset, b.view1Plane1Offset);
    EXPECT_EQ(a.view1Plane2Normal, b.view1Plane2Normal); EXPECT_EQ(a.view1Plane2Offset, b.view1Plane2Offset);
    EXPECT_EQ(a.lensFromWorldRotation, b.lensFromWorldRotation);
    EXPECT_EQ(a.lensFromWorldTranslation, b.lensFromWorldTranslation);
}

String writeToString(const Ptr<PrismModel>& m, const char* ext)
{
    FileStorage fs(ext, FileStorage::WRITE | FileStorage::MEMORY);
    m->write(fs);
    return fs.releaseAndGetString();
}

Ptr<PrismModel> readFromString(const String& text)
{
    FileStorage fs(text, FileStorage::READ | FileStorage::MEMORY);
    Ptr<PrismModel> m = PrismModel::create();
    m->read(fs.root());
    return m;
}

TEST(StereoUncertainty_PrismModel, writeReadRoundTrip)
{
    for (const char* ext : { ".yml", ".json" })
    {
        Ptr<PrismModel> m = PrismModel::create(perturbedGeometry());
        const String text = writeToString(m, ext);
        EXPECT_NE(String::npos, text.find("prism")) << text;
        Ptr<PrismModel> r = readFromString(text);
        expectSameGeometry(m->getGeometry(), r->getGeometry());
        Vec2d p, q;
        ASSERT_EQ(STATUS_OK, m->projectPoint(1, Vec3d(1, 2, 20), p));
        ASSERT_EQ(STATUS_OK, r->projectPoint(1, Vec3d(1, 2, 20), q));
        EXPECT_EQ(p, q) << ext;
    }
    // Optional nodes take their documented defaults.
    Ptr<PrismModel> r = readFromString(
        "%YAML:1.0\nmodel: prism\nimage_width: 1920\nimage_height: 1080\nu_split: 960\n"
        "camera: { fx: 910, fy: 910, cx: 960, cy: 540 }\nglass_index: 1.5168\n"
        "view0: { plane1: { normal: [0, 0, 1], d: 0.8 }, plane2: { normal: [0, 0, 1], d: 2.3 } }\n"
        "view1: { plane1: { normal: [0, 0, 1], d: 0.8 }, plane2: { normal: [0, 0, 1], d: 2.3 } }\n");
    const PrismModel::Geometry g = r->getGeometry();
    EXPECT_EQ(0, g.skew);
    EXPECT_EQ(0, g.k1);
    EXPECT_EQ(0, g.k2);
    EXPECT_EQ(Vec3d(), g.lensFromWorldRotation);
    EXPECT_EQ(Vec3d(), g.lensFromWorldTranslation);
}

TEST(StereoUncertainty_PrismModel, readRejectsBadFiles)
{
    const String good = writeToString(canonical(), ".yml");
    // The file with the line of `key` (the first one) replaced by `line`.
    auto edited = [&](const std::string& key, const std::string& line) {
        std::string s = good;
        const size_t at = s.find(key);
        CV_Assert(at != std::string::npos);
        const size_t begin = s.rfind('\n', at) + 1, end = s.find('\n', at);
        s.replace(begin, end - begin, line);
        return s;
    };
    auto reads = [](const std::string& text) { return [text]() { readFromString(text); }; };
    EXPECT_TRUE(throwsNaming(reads(edited("model:", "model: pinhole_rig")), "'model'"));
    EXPECT_TRUE(throwsNaming(reads(edited("glass_index:", "glass_indx: 1.5")), "'glass_index'"));
    EXPECT_TRUE(throwsNaming(reads(edited("image_width:", "image_width: wide")), "'image_width'"));
    EXPECT_TRUE(throwsNaming(reads(edited("fy:", "   fyy: 910")), "'camera.fy'"));
    // view1.plane2.normal is the last "normal" of the file: give it two entries.
    std::string s = good;
    const size_t at = s.rfind("normal: [");
    s.replace(at, s.find(']', at) - at + 1, "normal: [ 0.6, 0.8 ]");
    EXPECT_TRUE(throwsNaming(reads(s), "'view1.plane2.normal'"));
    // A well-formed file with an invalid value names the Geometry field.
    EXPECT_TRUE(throwsNaming(reads(edited("glass_index:", "glass_index: 0.5")), "glassIndex"));
    // A failed read leaves the model as it was.
    Ptr<PrismModel> m = PrismModel::create(perturbedGeometry());
    FileStorage fs(edited("glass_index:", "glass_index: 0.5"), FileStorage::READ | FileStorage::MEMORY);
    EXPECT_ANY_THROW(m->read(fs.root()));
    expectSameGeometry(perturbedGeometry(), m->getGeometry());
}

TEST(StereoUncertainty_PrismModel, sampleFileIsTheCanonicalModel)
{
    FileStorage fs(su_test::dataPath("paper_endoscope.yml"), FileStorage::READ);
    ASSERT_TRUE(fs.isOpened()) << su_test::dataPath("paper_endoscope.yml");
    Ptr<PrismModel> m = PrismModel::create(perturbedGeometry());
    m->read(fs.root());
    expectSameGeometry(PrismModel::Geometry(), m->getGeometry());
}

TEST(StereoUncertainty_PrismModel, calibrationFiles)
{
    // The io.hpp entry points know the prism model: the built-in name, the sample file, and a write/read
    // round trip of a calibration with a parameter covariance in paramNames() order.
    const std::vector<String> names = builtinModelNames();
    EXPECT_NE(names.end(), std::find(names.begin(), names.end(), String("paper-endoscope")));
    Ptr<PrismModel> builtin = builtinModel("paper-endoscope").dynamicCast<PrismModel>();
    ASSERT_FALSE(builtin.empty());
    expectSameGeometry(PrismModel::Geometry(), builtin->getGeometry());

    Ptr<PrismModel> sample = readCalibration(su_test::dataPath("paper_endoscope.yml")).model.dynamicCast<PrismModel>();
    ASSERT_FALSE(sample.empty());
    expectSameGeometry(PrismModel::Geometry(), sample->getGeometry());

    Calibration c;
    c.model = PrismModel::create(perturbedGeometry());
    Mat cov = Mat::zeros(26, 26, CV_64F);
    for (int i = 0; i < 26; ++i)
        cov.at<double>(i, i) = 1e-6 * (i + 1);
    c.paramCovariance = cov;
    const std::string file = cv::tempfile(".json");
    writeCalibration(file, c);
    const Calibration r = readCalibration(file);
    std::remove(file.c_str());
    Ptr<PrismModel> rm = r.model.dynamicCast<PrismModel>();
    ASSERT_FALSE(rm.empty());
    expectSameGeometry(perturbedGeometry(), rm->getGeometry());
    EXPECT_EQ(0, cv::norm(cov, r.paramCovariance, NORM_INF));
}

// Algorithm::save() writes the model under getDefaultName(), "StereoUncertainty.PrismModel", which
// cv::FileStorage refuses as a key ("Key names may only contain alphanumeric characters"): save() is wrapped
// for Python, so it must write the module's format at the root, in every format, and readCalibration() must
// read it back.
TEST(StereoUncertainty_PrismModel, saveWritesTheModuleFormatAtTheRoot)
{
    for (const char* ext : {".yml", ".xml", ".json"})
    {
        const Ptr<PrismModel> m = PrismModel::create(perturbedGeometry());
        const std::string file = cv::tempfile(ext);
        ASSERT_NO_THROW(m->save(file)) << ext;
        const Calibration back = readCalibration(file);
        std::remove(file.c_str());
        const Ptr<PrismModel> r = back.model.dynamicCast<PrismModel>();
        ASSERT_FALSE(r.empty()) << ext;
        expectSameGeometry(perturbedGeometry(), r->getGeometry());
    }
    const std::string file = cv::tempfile(".yml");
    ASSERT_NO_THROW(builtinModel("paper-endoscope")->save(file));
    FileStorage fs(file, FileStorage::READ);
    EXPECT_EQ((String)fs["model"], "prism");
    fs.release();
    std::remove(file.c_str());
}

}  // namespace
}  // namespace opencv_test
