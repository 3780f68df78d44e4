// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// PinholeRigModel: N pinhole views with OpenCV's distortion model (eq. (1) of Gorevoy et al. 2018).
//
// The forward map follows cv::projectPoints (OpenCV 4.x, cvProjectPoints2Internal) term by term, so that
// both give the same pixel to rounding. Everything that does not depend on the point (rotation matrices and
// their derivatives with respect to the rotation vector, tilt matrices, the projection centres) is computed
// once per view at construction: projectPoint() and backprojectPoint() work on fixed-size types only.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "in_place_params.hpp"
#include "persistence.hpp"
#include "backprojection_domain.hpp"
#include "projection_hessian.hpp"

namespace cv {
namespace stereo_uncertainty {

namespace {

const int kMaxDistCoeffs = 14;
//! Tolerance of the rotation check on 3x3 inputs: max |R^T R - I| and |det R - 1|.
const double kRotationTol = 1e-6;
//! Tolerance of the camera-matrix structure check: A(1,0), A(2,0), A(2,1) zero and A(2,2) one.
const double kCameraMatrixTol = 1e-12;
//! Newton's method for the undistortion stops when the residual, converted to pixels, is below this.
const double kUndistortTolPx = 1e-11;
//! Iteration cap of the undistortion (realistic distortion converges in 3-6 iterations).
const int kUndistortMaxIter = 50;
//! An undistortion iterate with |x| + |y| beyond this (normalized coordinates, i.e. ~90 deg off axis) diverged.
const double kUndistortMaxNorm = 1e6;

//! The fold radius is bracketed on a grid of incidence angles atan(r) of this step (rad, 0.25 deg) up to kFoldMaxAngle.
const double kFoldAngleStep = CV_PI / 720;
//! Beyond this incidence angle (rad, 89.75 deg; r = 229) a distortion that has not folded counts as monotonic.
const double kFoldMaxAngle = CV_PI / 2 - kFoldAngleStep;

const char* const kDistNames[kMaxDistCoeffs] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5",
                                                "k6", "s1", "s2", "s3", "s4", "taux", "tauy"};

bool isValidDistCount(int n)
{
    return n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14;
}

//! The calibrated values of one view, exactly what its block of k holds.
struct ViewParams
{
    double fx = 1, fy = 1, cx = 0, cy = 0, skew = 0;
    int numDist = 0;                       //!< 0, 4, 5, 8, 12 or 14
    double k[kMaxDistCoeffs] = {0};        //!< OpenCV order; entries >= numDist are zero
    Vec3d rvec, t;                         //!< world -> view: x = Rodrigues(rvec) X + t (mm)
    Size size;                             //!< px; 0x0 unknown
};

//! One view with everything precomputed for the per-point functions.
struct View
{
    ViewParams p;
    int offset = 0;          //!< index of p.fx in k
    bool rational = false;   //!< any of k4 k5 k6 nonzero
    bool tilted = false;     //!< taux or tauy nonzero
    bool nonRadial = false;  //!< any of p1 p2 s1 s2 s3 s4 nonzero
    bool radialOnly = false; //!< !rational && !tilted && !nonRadial: only k1 k2 k3 (distort() and projectPoint() skip the zero terms)
    bool checkFold = false;  //!< check the fold per point too (det of the Jacobian): nonRadial, or a radial part that may fold
    bool radialMayFold = false;  //!< the radial part may fold (radialFoldR2())
    double foldR2 = 0;       //!< r^2 (undistorted, normalized) where the radial distortion folds; +inf if never
    double foldRd = 0;       //!< the distorted radius there (+inf at a pole of the rational factor)
    Matx33d R;               //!< Rodrigues(rvec)
    Matx33d dR[3];           //!< dR/drx, dR/dry, dR/drz
    Vec3d centre;            //!< -R^T t, world frame, mm
    Vec3d dCentre[3];        //!< d centre / dr_k = -(dR/dr_k)^T t
    Matx33d tilt, dTiltX, dTiltY, invTilt;
    double undistortTol = 0; //!< kUndistortTolPx in normalized units
};

//! Terms of OpenCV's distortion at one normalized point (x, y), kept for the derivatives.
struct DistTerms
{
    double x, y, r2, r4, r6, a1, a2, a3, cdist, icdist2, g;
    double xd0, yd0;  //!< the distorted point (before the tilt)
};

/** OpenCV's distortion of (x, y) in cvProjectPoints2Internal's order; the Jacobian d(xd0,yd0)/d(x,y) if J. */
inline void distort(const View& V, double x, double y, DistTerms& d, Matx22d* J)
{
    const double* k = V.p.k;
    d.x = x;
    d.y = y;
    d.r2 = x * x + y * y;
    d.r4 = d.r2 * d.r2;
    d.r6 = d.r4 * d.r2;
    d.a1 = 2 * x * y;
    d.a2 = d.r2 + 2 * x * x;
    d.a3 = d.r2 + 2 * y * y;
    d.cdist = 1 + k[0] * d.r2 + k[1] * d.r4 + k[4] * d.r6;
    if (V.radialOnly)
    {
        // The general formulas below with k4..k6 = p1 = p2 = s1..s4 = 0: the same values (x cdist / 1 + 0 is
        // x cdist, dg = (dcdist - g 0) / 1 is dcdist; only the sign of an exact zero may differ).
        d.icdist2 = 1.;
        d.g = d.cdist;
        d.xd0 = x * d.cdist;
        d.yd0 = y * d.cdist;
        if (J)
        {
            const double dg = k[0] + 2 * k[1] * d.r2 + 3 * k[4] * d.r4;
            (*J)(0, 0) = d.g + 2 * x * x * dg;
            (*J)(0, 1) = (*J)(1, 0) = 2 * x * y * dg;
            (*J)(1, 1) = d.g + 2 * y * y * dg;
        }
        return;
    }
    d.icdist2 = V.rational ? 1. / (1 + k[5] * d.r2 + k[6] * d.r4 + k[7] * d.r6) : 1.;
    d.xd0 = x * d.cdist * d.icdist2 + k[2] * d.a1 + k[3] * d.a2 + k[8] * d.r2 + k[9] * d.r4;
    d.yd0 = y * d.cdist * d.icdist2 + k[2] * d.a3 + k[3] * d.a1 + k[10] * d.r2 + k[11] * d.r4;
    d.g = d.cdist * d.icdist2;
    if (J)
    {
        // radial factor g(r2) = cdist / den: dg/dr2 = (dcdist - g * dden) / den
        const double dcdist = k[0] + 2 * k[1] * d.r2 + 3 * k[4] * d.r4;
        const double dden = k[5] + 2 * k[6] * d.r2 + 3 * k[7] * d.r4;
        const double dg = (dcdist - d.g * dden) * d.icdist2;
        const double dsx = k[8] + 2 * k[9] * d.r2, dsy = k[10] + 2 * k[11] * d.r2;  // thin prism, d/dr2
        (*J)(0, 0) = d.g + 2 * x * x * dg + 2 * k[2] * y + 6 * k[3] * x + 2 * x * dsx;
        (*J)(0, 1) = 2 * x * y * dg + 2 * k[2] * x + 2 * k[3] * y + 2 * y * dsx;
        (*J)(1, 0) = 2 * x * y * dg + 2 * k[2] * x + 2 * k[3] * y + 2 * x * dsy;
        (*J)(1, 1) = d.g + 2 * y * y * dg + 6 * k[2] * y + 2 * k[3] * x + 2 * y * dsy;
    }
}

/** d(xd0, yd0)/d(coefficient i) for the first 12 coefficients (k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4). */
inline Vec2d distortionPartial(int i, const DistTerms& d)
{
    switch (i)
    {
    case 0: return Vec2d(d.x * d.icdist2 * d.r2, d.y * d.icdist2 * d.r2);
    case 1: return Vec2d(d.x * d.icdist2 * d.r4, d.y * d.icdist2 * d.r4);
    case 2: return Vec2d(d.a1, d.a3);
    case 3: return Vec2d(d.a2, d.a1);
    case 4: return Vec2d(d.x * d.icdist2 * d.r6, d.y * d.icdist2 * d.r6);
    case 5: return Vec2d(-d.x * d.g * d.icdist2 * d.r2, -d.y * d.g * d.icdist2 * d.r2);
    case 6: return Vec2d(-d.x * d.g * d.icdist2 * d.r4, -d.y * d.g * d.icdist2 * d.r4);
    case 7: return Vec2d(-d.x * d.g * d.icdist2 * d.r6, -d.y * d.g * d.icdist2 * d.r6);
    case 8: return Vec2d(d.r2, 0);
    case 9: return Vec2d(d.r4, 0);
    case 10: return Vec2d(0, d.r2);
    default: return Vec2d(0, d.r4);
    }
}

/** The first step of projectPoint(): the normalized coordinates (x, y) = (Xc0, Xc1) / Xc2 of X in the view's
frame and iz = 1 / Xc2, or the status of a point the view cannot image (not finite, behind it, numerically in
its plane z = 0, beyond the radius where the radial distortion folds). */
inline int normalizedPoint(const View& V, const Vec3d& X, double& iz, double& x, double& y)
{
    if (!(std::isfinite(X[0]) && std::isfinite(X[1]) && std::isfinite(X[2])))
        return STATUS_INVALID_INPUT;
    const Vec3d xc = V.R * X + V.p.t;
    if (!(xc[2] > 0))
        return STATUS_BEHIND_VIEW;
    iz = 1. / xc[2];
    x = xc[0] * iz;
    y = xc[1] * iz;
    const double r2 = x * x + y * y;
    if (!std::isfinite(r2))
        return STATUS_BEHIND_VIEW;  // x/z overflowed: the point is (numerically) in the plane z = 0
    if (!(r2 < V.foldR2))
        return STATUS_DISTORTION_FOLD;  // beyond the radius where the radial distortion folds over
    return STATUS_OK;
}

/** projectPoint() without d/dk for a radialOnly view: the general path's arithmetic without the tilt (the identity,
Ja Jt = Ja) and without the zero terms of the distortion, the same operations in the same order otherwise, so the
same pixel and d/dX (test_models_pinhole.cpp compares the two paths bit for bit, and this one with
cv::projectPoints and central differences). d/dX = (Ja Jd) Jproj R, Ja = [fx skew; 0 fy],
Jproj = [iz 0 -x iz; 0 iz -y iz]. */
inline int radialPixel(const View& V, double iz, double x, double y, double xd0, double yd0, const Matx22d& Jd,
                       Vec2d& imagePoint, Matx23d* dPoint);

inline int projectRadial(const View& V, const Vec3d& X, Vec2d& imagePoint, Matx23d* dPoint)
{
    double iz = 0, x = 0, y = 0;
    const int st = normalizedPoint(V, X, iz, x, y);
    if (st != STATUS_OK)
        return st;
    // distort() for a radialOnly view, written out without the terms that are not needed here.
    const double* k = V.p.k;
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double g = 1 + k[0] * r2 + k[1] * r4 + k[4] * r6;
    Matx22d Jd;
    if (dPoint || V.checkFold)
    {
        const double dg = k[0] + 2 * k[1] * r2 + 3 * k[4] * r4;
        Jd(0, 0) = g + 2 * x * x * dg;
        Jd(0, 1) = Jd(1, 0) = 2 * x * y * dg;
        Jd(1, 1) = g + 2 * y * y * dg;
    }
    return radialPixel(V, iz, x, y, x * g, y * g, Jd, imagePoint, dPoint);
}

/** The rest of projectRadial() from the normalized point (x, y), iz, the distorted point and its Jacobian Jd (read
only for dPoint or a fold check). */
inline int radialPixel(const View& V, double iz, double x, double y, double xd0, double yd0, const Matx22d& Jd,
                       Vec2d& imagePoint, Matx23d* dPoint)
{
    const ViewParams& p = V.p;
    if (V.checkFold && !(Jd(0, 0) * Jd(1, 1) - Jd(0, 1) * Jd(1, 0) > 0))
        return STATUS_DISTORTION_FOLD;
    imagePoint[0] = xd0 * p.fx + p.skew * yd0 + p.cx;
    imagePoint[1] = yd0 * p.fy + p.cy;
    if (!(std::isfinite(imagePoint[0]) && std::isfinite(imagePoint[1])))
        return STATUS_BEHIND_VIEW;
    if (!dPoint)
        return STATUS_OK;
    const double m00 = p.fx * Jd(0, 0) + p.skew * Jd(1, 0), m01 = p.fx * Jd(0, 1) + p.skew * Jd(1, 1);
    const double m10 = p.fy * Jd(1, 0), m11 = p.fy * Jd(1, 1);
    const double px = -x * iz, py = -y * iz;
    const double c[2][3] = {{m00 * iz, m01 * iz, m00 * px + m01 * py}, {m10 * iz, m11 * iz, m10 * px + m11 * py}};
    const Matx33d& R = V.R;
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 3; ++j)
            (*dPoint)(i, j) = c[i][0] * R(0, j) + c[i][1] * R(1, j) + c[i][2] * R(2, j);
    return STATUS_OK;
}

/** The Hessians H[c] = d2 (xd0, yd0)[c] / d(x, y)2 of OpenCV's distortion at the terms d of (x, y), s = r2:
the radial factor g(s) = N(s)/D(s) with g' = (N' - g D')/D, g'' = (N'' - 2 g' D' - g D'')/D, ds/da_i = 2 a_i;
(a_c g)_ij = g' (delta_ci s_j + delta_cj s_i) + a_c (g'' s_i s_j + 2 g' delta_ij); the tangential and
thin-prism terms are polynomials (s^2)_ij = 8 a_i a_j + 4 s delta_ij. */
inline void distortionHessian(const View& V, const DistTerms& d, Matx22d H[2])
{
    const double* k = V.p.k;
    const double s = d.r2, g = d.g, inv = d.icdist2;
    const double dN = k[0] + 2 * k[1] * s + 3 * k[4] * s * s, ddN = 2 * k[1] + 6 * k[4] * s;
    if (V.radialOnly)
    {
        // The general formulas below with D = 1 and no tangential or thin-prism terms (which add zeros): g' = N',
        // g'' = N'', the same values.
        const double a[2] = {d.x, d.y}, si[2] = {2 * d.x, 2 * d.y};
        for (int c = 0; c < 2; ++c)
            for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 2; ++j)
                    H[c](i, j) = dN * ((c == i ? si[j] : 0.) + (c == j ? si[i] : 0.)) +
                                 a[c] * (ddN * si[i] * si[j] + (i == j ? 2 * dN : 0.));
        return;
    }
    const double dD = k[5] + 2 * k[6] * s + 3 * k[7] * s * s, ddD = 2 * k[6] + 6 * k[7] * s;
    const double g1 = (dN - g * dD) * inv, g2 = (ddN - 2 * g1 * dD - g * ddD) * inv;
    const double a[2] = {d.x, d.y}, si[2] = {2 * d.x, 2 * d.y};
    for (int c = 0; c < 2; ++c)
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j)
                H[c](i, j) = g1 * ((c == i ? si[j] : 0.) + (c == j ? si[i] : 0.)) +
                             a[c] * (g2 * si[i] * si[j] + (i == j ? 2 * g1 : 0.)) +
                             k[8 + 2 * c] * (i == j ? 2. : 0.) +
                             k[9 + 2 * c] * (8 * a[i] * a[j] + (i == j ? 4 * s : 0.));
    // p1 (k[2]): 2xy in xd0, x^2 + 3y^2 in yd0; p2 (k[3]): 3x^2 + y^2 in xd0, 2xy in yd0
    H[0] += Matx22d(6 * k[3], 2 * k[2], 2 * k[2], 2 * k[3]);
    H[1] += Matx22d(2 * k[2], 2 * k[3], 2 * k[3], 6 * k[2]);
}

/** The Hessians H[r] = d2 h_r / da2 of the dehomogenized homography h(a) = (q0/q2, q1/q2), q = T (a, 1):
-(T_rc T_2d + T_rd T_2c) / q2^2 + 2 q_r T_2c T_2d / q2^3. */
inline void homographyHessian(const Matx33d& T, const Vec3d& q, Matx22d H[2])
{
    const double inv = q[2] != 0 ? 1. / q[2] : 1.;  // as applyHomography()
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c)
            for (int e = 0; e < 2; ++e)
                H[r](c, e) = -(T(r, c) * T(2, e) + T(r, e) * T(2, c)) * inv * inv + 2 * q[r] * T(2, c) * T(2, e) * inv * inv * inv;
}

/** The squared radius s* = r*^2 (undistorted, normalized) up to which the radial part of the distortion,
r -> r_d(r) = r N(r^2) / D(r^2) with N = 1 + k1 s + k2 s^2 + k3 s^3 and D = 1 + k4 s + k5 s^2 + k6 s^3, is
one-to-one, and r_d(r*) in rd. Folding starts at the first s > 0 where D vanishes (a pole of the rational
factor: r_d jumps from +inf to -inf) or where dr_d/dr = P(s) / D(s)^2 vanishes,
P(s) = N D + 2 s (N' D - N D') (the first maximum of r_d). Both D and P are 1 at s = 0, so s* is the first
sign change of min(D, P): bracketed on a grid of incidence angles, then bisected.
A fold narrower than the grid step may be missed here; the per-point Jacobian check of projectPoint() and
backprojectPoint() still rejects points inside it. +inf when the radial distortion is monotonic up to
kFoldMaxAngle (always when no coefficient of D and P is negative; mayFold is false only then). */
double radialFoldR2(const double* k, double& rd, bool& mayFold)
{
    const double k1 = k[0], k2 = k[1], k3 = k[4], k4 = k[5], k5 = k[6], k6 = k[7];
    rd = std::numeric_limits<double>::infinity();
    mayFold = false;
    // P's coefficients; Descartes' rule of signs: no negative coefficient, no positive root.
    const double n[4] = {1, k1, k2, k3}, dn[4] = {1, k4, k5, k6};
    double pc[7] = {0, 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            pc[i + j] += n[i] * dn[j] * (1 + 2 * i - 2 * j);  // s^(i+j) terms of N D + 2s(N'D - N D')
    bool anyNegative = false;
    for (int i = 0; i < 7; ++i)
        anyNegative = anyNegative || pc[i] < 0;
    for (int i = 0; i < 4; ++i)
        anyNegative = anyNegative || dn[i] < 0;
    if (!anyNegative)
        return std::numeric_limits<double>::infinity();
    mayFold = true;
    const auto monotonic = [&](double s) {
        const double D = 1 + s * (k4 + s * (k5 + s * k6));
        double P = pc[6];
        for (int i = 5; i >= 0; --i)
            P = P * s + pc[i];
        return D > 0 && P > 0;
    };
    // r^2 = tan^2 of the grid's incidence angles, computed once (thread-safe static initialization).
    static const std::vector<double> grid = [] {
        std::vector<double> g;
        for (int i = 1; i * kFoldAngleStep <= kFoldMaxAngle + 1e-12; ++i)
            g.push_back(std::pow(std::tan(i * kFoldAngleStep), 2));
        return g;
    }();
    double lo = 0, hi = -1;
    for (const double s : grid)
    {
        if (!monotonic(s))
        {
            hi = s;
            break;
        }
        lo = s;
    }
    if (hi < 0)
        return std::numeric_limits<double>::infinity();
    // 48 halvings shrink the bracket (one grid step) by 2^-48: to ~1e-16 of s at 45 deg, ~2e-15 at 89 deg.
    for (int it = 0; it < 48; ++it)
    {
        const double mid = 0.5 * (lo + hi);
        (monotonic(mid) ? lo : hi) = mid;
    }
    const double D = 1 + lo * (k4 + lo * (k5 + lo * k6));
    if (1 + hi * (k4 + hi * (k5 + hi * k6)) > 0)  // a maximum, not a pole: r_d there is finite
        rd = std::sqrt(lo) * (1 + lo * (k1 + lo * (k2 + lo * k3))) / D;
    return lo;
}

/** Dehomogenized homography h(a) = (q0/q2, q1/q2), q = H (a0, a1, 1); its Jacobian d h/d a if J. */
inline Vec2d applyHomography(const Matx33d& H, double a0, double a1, Vec3d& q, Matx22d* J)
{
    q = H * Vec3d(a0, a1, 1);
    const double inv = q[2] != 0 ? 1. / q[2] : 1.;  // as cv::projectPoints
    if (J)
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c)
                (*J)(r, c) = (H(r, c) * q[2] - H(2, c) * q[r]) * inv * inv;
    return Vec2d(q[0] * inv, q[1] * inv);
}

/** d h/d tau of the tilt h(a; tau) at fixed a, given q = T (a, 1) and dT/dtau. */
inline Vec2d tiltPartial(const Matx33d& dT, double a0, double a1, const Vec3d& q)
{
    const Vec3d dq = dT * Vec3d(a0, a1, 1);
    const double inv = q[2] != 0 ? 1. / q[2] : 1.;
    return Vec2d((dq[0] * q[2] - q[0] * dq[2]) * inv * inv, (dq[1] * q[2] - q[1] * dq[2]) * inv * inv);
}

/** The tilted-sensor matrix of OpenCV's CALIB_TILTED_MODEL, its derivatives and its inverse:
T = P(R) R with R = Ry(tauY) Rx(tauX) and P(R) = [R22 0 -R02; 0 R22 -R12; 0 0 1]. */
void tiltMatrices(double tauX, double tauY, Matx33d& T, Matx33d& dTdX, Matx33d& dTdY, Matx33d& Tinv)
{
    const double cX = std::cos(tauX), sX = std::sin(tauX), cY = std::cos(tauY), sY = std::sin(tauY);
    const Matx33d rotX(1, 0, 0, 0, cX, sX, 0, -sX, cX), rotY(cY, 0, -sY, 0, 1, 0, sY, 0, cY);
    const Matx33d dRotX(0, 0, 0, 0, -sX, cX, 0, -cX, -sX), dRotY(-sY, 0, -cY, 0, 0, 0, cY, 0, -sY);
    const auto projZ = [](const Matx33d& M, double corner) {
        return Matx33d(M(2, 2), 0, -M(0, 2), 0, M(2, 2), -M(1, 2), 0, 0, corner);
    };
    const Matx33d rotXY = rotY * rotX, dX = rotY * dRotX, dY = dRotY * rotX;
    const Matx33d P = projZ(rotXY, 1);
    T = P * rotXY;
    dTdX = P * dX + projZ(dX, 0) * rotXY;
    dTdY = P * dY + projZ(dY, 0) * rotXY;
    const double inv = 1. / rotXY(2, 2);
    Tinv = rotXY.t() * Matx33d(inv, 0, inv * rotXY(0, 2), 0, inv, inv * rotXY(1, 2), 0, 0, 1);
}

//! A 1-channel CV_64F copy of an input of depth CV_32F/CV_64F (multi-channel 1x1 / Nx1 inputs are unrolled).
Mat toDouble(const Mat& m, const String& name)
{
    if (m.empty())
        return Mat();
    if (m.depth() != CV_32F && m.depth() != CV_64F)
        CV_Error(Error::StsBadArg, format("%s must be CV_64F or CV_32F, got %s", name.c_str(), detail::describeMat(m).c_str()));
    Mat src = m;
    if (m.channels() > 1)
    {
        if (m.rows != 1 && m.cols != 1)
            CV_Error(Error::StsBadArg, format("%s must be a 1-channel matrix, got %s", name.c_str(), detail::describeMat(m).c_str()));
        src = m.reshape(1, 1);
    }
    Mat out;
    src.convertTo(out, CV_64F);
    return out;
}

void checkFinite(const Mat& m, const String& name)
{
    for (int r = 0; r < m.rows; ++r)
        for (int c = 0; c < m.cols; ++c)
            if (!std::isfinite(m.at<double>(r, c)))
                CV_Error(Error::StsBadArg, format("%s must be finite, entry (%d,%d) is %g", name.c_str(), r, c,
                                                  m.at<double>(r, c)));
}

void parseCameraMatrix(const Mat& in, const String& name, ViewParams& p)
{
    const Mat A = toDouble(in, name);
    if (A.rows != 3 || A.cols != 3)
        CV_Error(Error::StsBadSize, format("%s must be a 3x3 CV_64F matrix, got %s", name.c_str(), detail::describeMat(in).c_str()));
    checkFinite(A, name);
    const double* a = A.ptr<double>();
    if (std::abs(a[3]) > kCameraMatrixTol || std::abs(a[6]) > kCameraMatrixTol || std::abs(a[7]) > kCameraMatrixTol ||
        std::abs(a[8] - 1) > kCameraMatrixTol)
        CV_Error(Error::StsBadArg, format("%s must have the form [fx skew cx; 0 fy cy; 0 0 1], got A(1,0) = %g and "
                                          "last row (%g, %g, %g)", name.c_str(), a[3], a[6], a[7], a[8]));
    if (!(a[0] > 0) || !(a[4] > 0))
        CV_Error(Error::StsBadArg, format("%s must have fx > 0 and fy > 0, got fx = %g, fy = %g", name.c_str(), a[0], a[4]));
    p.fx = a[0];
    p.skew = a[1];
    p.cx = a[2];
    p.fy = a[4];
    p.cy = a[5];
}

void checkTilt(double tau, const String& name)
{
    if (!(std::abs(tau) < CV_PI / 2))
        CV_Error(Error::StsBadArg, format("%s must be a tilt angle in (-pi/2, pi/2) rad, got %g", name.c_str(), tau));
}

void parseDistortion(const Mat& in, const String& name, ViewParams& p)
{
    const Mat D = toDouble(in, name);
    const int n = (int)D.total();
    if ((!D.empty() && D.rows != 1 && D.cols != 1) || !isValidDistCount(n))
        CV_Error(Error::StsBadSize, format("%s must have 0, 4, 5, 8, 12 or 14 coefficients (a row or column vector), "
                                           "got %s", name.c_str(), detail::describeMat(in).c_str()));
    if (n > 0)
        checkFinite(D.reshape(1, 1), name);
    p.numDist = n;
    for (int i = 0; i < kMaxDistCoeffs; ++i)
        p.k[i] = i < n ? D.at<double>(i) : 0.;
    if (n == 14)
    {
        checkTilt(p.k[12], name + " (taux)");
        checkTilt(p.k[13], name + " (tauy)");
    }
}

Vec3d parseRotation(const Mat& in, const String& name)
{
    const Mat m = toDouble(in, name);
    if (m.rows == 3 && m.cols == 3)
    {
        checkFinite(m, name);
        const Matx33d R(m.ptr<double>());
        const double orth = norm(R.t() * R - Matx33d::eye(), NORM_INF), det = determinant(R);
        if (!(orth <= kRotationTol) || !(std::abs(det - 1) <= kRotationTol))
            CV_Error(Error::StsBadArg, format("%s must be a rotation matrix to 1e-6: |R^T R - I| = %.3g (max entry), "
                                              "det = %.9g", name.c_str(), orth, det));
        Vec3d r;
        Rodrigues(R, r);
        return r;
    }
    if (m.total() == 3 && (m.rows == 1 || m.cols == 1))
    {
        checkFinite(m.reshape(1, 1), name);
        return Vec3d(m.at<double>(0), m.at<double>(1), m.at<double>(2));
    }
    CV_Error(Error::StsBadSize, format("%s must be a 3x3 rotation matrix or a 3x1 rotation vector, got %s", name.c_str(),
                                       detail::describeMat(in).c_str()));
}

Vec3d parseTranslation(const Mat& in, const String& name)
{
    const Mat m = toDouble(in, name);
    if (m.total() != 3 || (m.rows != 1 && m.cols != 1))
        CV_Error(Error::StsBadSize, format("%s must be a 3x1 translation vector (mm), got %s", name.c_str(),
                                           detail::describeMat(in).c_str()));
    checkFinite(m.reshape(1, 1), name);
    return Vec3d(m.at<double>(0), m.at<double>(1), m.at<double>(2));
}

void checkImageSize(const Size& s, const String& name)
{
    if (!((s.width > 0 && s.height > 0) || (s.width == 0 && s.height == 0)))
        CV_Error(Error::StsBadArg, format("%s must be positive, or 0x0 for unknown, got %dx%d", name.c_str(), s.width,
                                          s.height));
}

//! Indices in ViewParams::k of the radial coefficients k1 k2 k3 k4 k5 k6 (what radialFoldR2() reads).
const int kRadialCoeffs[6] = {0, 1, 4, 5, 6, 7};

/** The derived quantities of the distortion coefficients p.k (flags, fold radius, tilt matrices); the fold radius
only when `radial` (the radial coefficients changed), the tilt matrices only when `tilt` (taux or tauy did). */
void deriveDistortion(const ViewParams& p, View& V, bool radial = true, bool tilt = true)
{
    V.rational = p.k[5] != 0 || p.k[6] != 0 || p.k[7] != 0;
    V.tilted = p.k[12] != 0 || p.k[13] != 0;
    V.nonRadial = p.k[2] != 0 || p.k[3] != 0 || p.k[8] != 0 || p.k[9] != 0 || p.k[10] != 0 || p.k[11] != 0;
    if (radial)
        V.foldR2 = radialFoldR2(p.k, V.foldRd, V.radialMayFold);
    V.checkFold = V.nonRadial || V.radialMayFold;
    V.radialOnly = !V.rational && !V.tilted && !V.nonRadial;
    if (tilt)
        tiltMatrices(p.k[12], p.k[13], V.tilt, V.dTiltX, V.dTiltY, V.invTilt);
}

//! The derived quantities of the rotation vector p.rvec: R and dR/dr.
void deriveRotation(const ViewParams& p, View& V)
{
    Matx33d R;
    Matx<double, 3, 9> dRdr;
    Rodrigues(p.rvec, R, dRdr);  // dRdr(k, 3*i + j) = dR(i,j)/dr_k
    V.R = R;
    for (int k = 0; k < 3; ++k)
        V.dR[k] = Matx33d(&dRdr.val[9 * k]);
}

//! What depends on R and t, and on the focal lengths.
void derivePose(const ViewParams& p, View& V)
{
    V.centre = -(V.R.t() * p.t);
    for (int k = 0; k < 3; ++k)
        V.dCentre[k] = -(V.dR[k].t() * p.t);
    V.undistortTol = kUndistortTolPx / std::max(p.fx, p.fy);
}

//! The views' derived quantities, from their parameters.
View makeView(const ViewParams& p, int offset)
{
    View V;
    V.p = p;
    V.offset = offset;
    deriveDistortion(p, V);
    deriveRotation(p, V);
    derivePose(p, V);
    return V;
}

/** V with the parameters p: makeView(p, V.offset), recomputing only the derived quantities whose parameters
changed (the drawn calibrations of the propagators change a few parameters at a time, one per sigma point of
the UT); the same values, as each is the same function of the same parameters. */
void updateView(const ViewParams& p, View& V)
{
    const bool distortion = !std::equal(p.k, p.k + kMaxDistCoeffs, V.p.k);
    bool radial = false;
    for (const int i : kRadialCoeffs)
        radial = radial || p.k[i] != V.p.k[i];
    const bool tilt = p.k[12] != V.p.k[12] || p.k[13] != V.p.k[13];
    const bool rotation = p.rvec != V.p.rvec;
    const bool pose = rotation || p.t != V.p.t || p.fx != V.p.fx || p.fy != V.p.fy;
    V.p = p;
    if (distortion)
        deriveDistortion(p, V, radial, tilt);
    if (rotation)
        deriveRotation(p, V);
    if (pose)
        derivePose(p, V);
}

//! The entries of an array of arrays (vector<Mat>, vector<Vec3d>, vector<Matx33d>, ...), as matrices.
std::vector<Mat> listOf(InputArrayOfArrays a)
{
    std::vector<Mat> out;
    if (a.empty())
        return out;
    a.getMatVector(out);
    if (a.kind() == _InputArray::STD_VECTOR)  // vector<Matx33d>: each entry comes as 1x9
        for (Mat& m : out)
            if (m.rows == 1 && m.cols == 9)
                m = m.reshape(1, 3);
    return out;
}

// ---- reading the module's file format (the readers and error style of persistence.hpp) -----------------

const char* const kDistortionExpected =
    "a 1xN or Nx1 CV_64F matrix with N = 4, 5, 8, 12 or 14 distortion coefficients (or empty)";

//! A 3x3 matrix node, also as a plain sequence of 9 numbers (row-major).
Mat read3x3(const FileNode& n, const String& name, const String& expected)
{
    const Mat m = detail::readMatrix(String(), n, name, expected);
    return m.total() == 9 && (m.rows == 1 || m.cols == 1) ? m.reshape(1, 3) : m;
}

//! An optional integer node: 0 when absent.
int readOptionalInt(const FileNode& parent, const char* key, const String& parentName)
{
    const FileNode n = parent[key];
    return detail::isMissing(n) ? 0 : detail::readInt(String(), n, parentName + "." + key);
}

ViewParams readView(const FileNode& v, const String& name)
{
    using detail::nodeName;
    detail::checkMap(String(), v, name, "a map (image_width, image_height, camera_matrix, distortion_coefficients, "
                                        "rotation, translation)");
    ViewParams p;
    p.size = Size(readOptionalInt(v, "image_width", name), readOptionalInt(v, "image_height", name));
    checkImageSize(p.size, nodeName(name + ".image_width/image_height"));

    const String cmName = name + ".camera_matrix", cmExpected = "a 3x3 CV_64F matrix";
    parseCameraMatrix(read3x3(detail::requireNode(String(), v, "camera_matrix", cmName, cmExpected), cmName, cmExpected),
                      nodeName(cmName), p);

    const String dName = name + ".distortion_coefficients";
    const FileNode dn = v["distortion_coefficients"];
    if (!detail::isMissing(dn))
        parseDistortion(detail::readMatrix(String(), dn, dName, kDistortionExpected), nodeName(dName), p);

    const String rName = name + ".rotation", rvName = name + ".rotation_vector";
    const FileNode rn = v["rotation"], rvn = v["rotation_vector"];
    if (!detail::isMissing(rn) && !detail::isMissing(rvn))
        detail::fileError(Error::StsParseError, String(), "nodes '" + rName + "' and '" + rvName + "' are mutually "
                                                          "exclusive; give one of them");
    if (!detail::isMissing(rn))
    {
        const String expected = "a 3x3 CV_64F rotation matrix";
        const Mat R = read3x3(rn, rName, expected);
        if (R.rows != 3 || R.cols != 3)
            detail::fileError(Error::StsParseError, String(), nodeName(rName) + " must be " + expected + ", got " +
                                                              detail::describeMat(R));
        p.rvec = parseRotation(R, nodeName(rName));
    }
    else if (!detail::isMissing(rvn))
        p.rvec = parseRotation(detail::readVector(String(), rvn, rvName, {3}, "a 3x1 CV_64F rotation vector"),
                               nodeName(rvName));
    else
        detail::missingNode(String(), rName, "a 3x3 CV_64F rotation matrix, or '" + rvName + "', a 3x1 rotation vector");

    const String tName = name + ".translation";
    p.t = parseTranslation(detail::readMatrix(String(), detail::requireNode(String(), v, "translation", tName,
                                                                           "a 3x1 CV_64F vector, mm"),
                                              tName, "a 3x1 CV_64F vector, mm"),
                           nodeName(tName));
    return p;
}

/** The Hessian of projectPointHessian() from the normalized point (x, y), iz = 1 / z, the distortion terms d and
their Jacobian Jd there (see projectPointHessian()). */
int weightedHessian(const View& V, double iz, double x, double y, const DistTerms& d, const Matx22d& Jd, const Vec2d& w,
                    Matx33d& hessian)
{
    const ViewParams& p = V.p;
    const Vec2d wa(p.fx * w[0], p.skew * w[0] + p.fy * w[1]);  // Ja^T w
    Matx22d HD[2];
    distortionHessian(V, d, HD);
    Vec2d wt = wa;
    Matx22d Ha = Matx22d::zeros();
    if (V.tilted)
    {
        Vec3d q;
        Matx22d Jt, Ht[2];
        applyHomography(V.tilt, d.xd0, d.yd0, q, &Jt);
        if (!(q[2] > 0))
            return STATUS_DISTORTION_FOLD;
        homographyHessian(V.tilt, q, Ht);
        wt = Jt.t() * wa;
        Ha = Jd.t() * (wa[0] * Ht[0] + wa[1] * Ht[1]) * Jd;
    }
    Ha += wt[0] * HD[0] + wt[1] * HD[1];
    const Vec2d g = Jd.t() * wt;
    const double a = Ha(0, 0), b = 0.5 * (Ha(0, 1) + Ha(1, 0)), c = Ha(1, 1), iz2 = iz * iz;
    const double h02 = -(a * x + b * y) - g[0], h12 = -(b * x + c * y) - g[1];
    const double h22 = a * x * x + 2 * b * x * y + c * y * y + 2 * (x * g[0] + y * g[1]);
    const Matx33d Hc(a * iz2, b * iz2, h02 * iz2, b * iz2, c * iz2, h12 * iz2, h02 * iz2, h12 * iz2, h22 * iz2);
    hessian = V.R.t() * Hc * V.R;
    return STATUS_OK;
}

//! r = c .* (proj - observed) and Rx = diag(c) dy, as TriangulationProblem::residual() forms them.
inline void whitenedResidual(const Vec2d& proj, const Matx23d& dy, const Vec2d& observed, const Vec2d& c, Vec2d& r,
                             Matx23d& Rx)
{
    for (int a = 0; a < 2; ++a)
    {
        r[a] = c[a] * (proj[a] - observed[a]);
        for (int b = 0; b < 3; ++b)
            Rx(a, b) = c[a] * dy(a, b);
    }
}

// ---- the model -----------------------------------------------------------------------------------------------

class PinholeRigModel_Impl CV_FINAL : public PinholeRigModel, public detail::InPlaceParams,
                                     public detail::ProjectionHessian, public detail::BackprojectionDomain
{
public:
    PinholeRigModel_Impl() {}
    explicit PinholeRigModel_Impl(const std::vector<ViewParams>& params) { setViews(params); }

    int numViews() const CV_OVERRIDE { return (int)views_.size(); }
    Size imageSize(int view) const CV_OVERRIDE { return viewAt(view).p.size; }
    bool hasExplicitForward() const CV_OVERRIDE { return true; }
    int numParams() const CV_OVERRIDE { return numParams_; }
    int paramOffset(int view) const CV_OVERRIDE { return viewAt(view).offset; }
    double distortionFoldRadius(int view) const CV_OVERRIDE { return std::sqrt(viewAt(view).foldR2); }
    bool empty() const CV_OVERRIDE { return views_.empty(); }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.PinholeRigModel"; }

    bool isInImage(int view, const Point2d& p) const CV_OVERRIDE
    {
        const Size& s = viewAt(view).p.size;
        if (s.width == 0 && s.height == 0)
            return std::isfinite(p.x) && std::isfinite(p.y);
        return p.x >= -0.5 && p.x <= s.width - 0.5 && p.y >= -0.5 && p.y <= s.height - 0.5;
    }

    std::vector<String> paramNames() const CV_OVERRIDE
    {
        static const char* const intrinsic[] = {"fx", "fy", "cx", "cy", "skew"};
        static const char* const pose[] = {"rx", "ry", "rz", "tx", "ty", "tz"};
        std::vector<String> names;
        names.reserve(numParams_);
        for (size_t i = 0; i < views_.size(); ++i)
        {
            const String pre = format("view%d.", (int)i);
            for (const char* n : intrinsic) names.push_back(pre + n);
            for (int j = 0; j < views_[i].p.numDist; ++j) names.push_back(pre + kDistNames[j]);
            for (const char* n : pose) names.push_back(pre + n);
        }
        return names;
    }

    void getParams(OutputArray params) const CV_OVERRIDE
    {
        params.create(numParams_, 1, CV_64F);
        Mat k = params.getMat();
        for (const View& V : views_)
        {
            double* o = k.ptr<double>() + V.offset;
            const ViewParams& p = V.p;
            o[0] = p.fx; o[1] = p.fy; o[2] = p.cx; o[3] = p.cy; o[4] = p.skew;
            for (int j = 0; j < p.numDist; ++j) o[5 + j] = p.k[j];
            for (int j = 0; j < 3; ++j) { o[5 + p.numDist + j] = p.rvec[j]; o[8 + p.numDist + j] = p.t[j]; }
        }
    }

    Ptr<ImageFormationModel> withParams(InputArray params) const CV_OVERRIDE
    {
        Mat k;
        if (!params.empty())
        {
            const Mat m = params.getMat();
            if (m.channels() != 1 || (m.depth() != CV_64F && m.depth() != CV_32F) || (m.rows != 1 && m.cols != 1))
                CV_Error(Error::StsBadArg, format("params must be a 1-channel CV_64F vector of numParams() = %d entries, "
                                                  "got %s", numParams_, detail::describeMat(m).c_str()));
            m.reshape(1, (int)m.total()).convertTo(k, CV_64F);
        }
        if ((int)k.total() != numParams_)
            CV_Error(Error::StsBadArg, format("params must have numParams() = %d entries, got %d", numParams_,
                                              (int)k.total()));
        Ptr<PinholeRigModel_Impl> m = makePtr<PinholeRigModel_Impl>(*this);
        if (!m->assignParams(k.ptr<double>()))
            throwInvalidParams(k.ptr<double>());
        return m;
    }

    Ptr<ImageFormationModel> copyForUpdates() const CV_OVERRIDE { return makePtr<PinholeRigModel_Impl>(*this); }

    bool assignParams(const double* k) CV_OVERRIDE
    {
        for (int i = 0; i < numParams_; ++i)
            if (!std::isfinite(k[i]))
                return false;
        for (View& V : views_)
        {
            const double* a = k + V.offset;
            ViewParams p = V.p;
            if (!(a[0] > 0) || !(a[1] > 0))
                return false;
            p.fx = a[0]; p.fy = a[1]; p.cx = a[2]; p.cy = a[3]; p.skew = a[4];
            for (int j = 0; j < p.numDist; ++j) p.k[j] = a[5 + j];
            if (p.numDist == 14)
                for (int j = 12; j < 14; ++j)
                    if (!(std::abs(p.k[j]) < CV_PI / 2))
                        return false;
            p.rvec = Vec3d(a[5 + p.numDist], a[6 + p.numDist], a[7 + p.numDist]);
            p.t = Vec3d(a[8 + p.numDist], a[9 + p.numDist], a[10 + p.numDist]);
            updateView(p, V);
        }
        return true;
    }

    Mat cameraMatrix(int view) const CV_OVERRIDE
    {
        const ViewParams& p = viewAt(view).p;
        return Mat(Matx33d(p.fx, p.skew, p.cx, 0, p.fy, p.cy, 0, 0, 1), true);
    }

    Mat distCoeffs(int view) const CV_OVERRIDE
    {
        const ViewParams& p = viewAt(view).p;
        if (p.numDist == 0)
            return Mat();
        return Mat(1, p.numDist, CV_64F, const_cast<double*>(p.k)).clone();
    }

    void getPose(int view, OutputArray R, OutputArray t) const CV_OVERRIDE
    {
        const View& V = viewAt(view);
        Mat(V.R, true).copyTo(R);
        Mat(V.p.t, true).copyTo(t);
    }

    int projectPoint(int view, const Vec3d& X, Vec2d& imagePoint, Matx23d* dPoint, double* dParams) const CV_OVERRIDE
    {
        const View& V = viewAt(view);
        if (V.radialOnly && !dParams)
            return projectRadial(V, X, imagePoint, dPoint);
        const ViewParams& p = V.p;
        double iz = 0, x = 0, y = 0;
        const int st = normalizedPoint(V, X, iz, x, y);
        if (st != STATUS_OK)
            return st;
        const bool needJ = dPoint || dParams;
        DistTerms d;
        Matx22d Jd;
        distort(V, x, y, d, needJ || V.checkFold ? &Jd : 0);
        if (V.checkFold && !(Jd(0, 0) * Jd(1, 1) - Jd(0, 1) * Jd(1, 0) > 0))
            return STATUS_DISTORTION_FOLD;  // the tangential / thin-prism terms (or a fold the grid missed) fold the image here
        double xd = d.xd0, yd = d.yd0;
        Vec3d q(d.xd0, d.yd0, 1);
        Matx22d Jt = Matx22d::eye();
        if (V.tilted)
        {
            const Vec2d h = applyHomography(V.tilt, d.xd0, d.yd0, q, needJ ? &Jt : 0);
            if (!(q[2] > 0))
                return STATUS_DISTORTION_FOLD;  // the tilt's homography maps the point through infinity
            xd = h[0];
            yd = h[1];
        }
        imagePoint[0] = xd * p.fx + p.skew * yd + p.cx;
        imagePoint[1] = yd * p.fy + p.cy;
        if (!(std::isfinite(imagePoint[0]) && std::isfinite(imagePoint[1])))
            return STATUS_BEHIND_VIEW;  // x/z overflowed: the point is (numerically) in the plane z = 0
        if (!needJ)
            return STATUS_OK;

        const Matx22d Ja(p.fx, p.skew, 0, p.fy);
        const Matx22d M = Ja * Jt;                                   // d(u,v)/d(xd0,yd0)
        const Matx23d Jproj(iz, 0, -x * iz, 0, iz, -y * iz);         // d(x,y)/d(camera-frame point)
        const Matx23d Jc = (M * Jd) * Jproj;                         // d(u,v)/d(camera-frame point)
        if (dPoint)
            *dPoint = Jc * V.R;
        if (dParams)
        {
            const int np = numParams_;
            std::fill(dParams, dParams + 2 * np, 0.);
            double* r0 = dParams + V.offset;
            double* r1 = dParams + np + V.offset;
            r0[0] = xd;                 // fx
            r1[1] = yd;                 // fy
            r0[2] = 1;                  // cx
            r1[3] = 1;                  // cy
            r0[4] = yd;                 // skew
            const int nRadial = std::min(p.numDist, 12);
            for (int j = 0; j < nRadial; ++j)
            {
                const Vec2d du = M * distortionPartial(j, d);
                r0[5 + j] = du[0];
                r1[5 + j] = du[1];
            }
            if (p.numDist == 14)
            {
                const Vec2d dx = Ja * tiltPartial(V.dTiltX, d.xd0, d.yd0, q);
                const Vec2d dy = Ja * tiltPartial(V.dTiltY, d.xd0, d.yd0, q);
                r0[17] = dx[0]; r1[17] = dx[1];
                r0[18] = dy[0]; r1[18] = dy[1];
            }
            const int o = 5 + p.numDist;
            for (int k = 0; k < 3; ++k)
            {
                const Vec2d dr = Jc * (V.dR[k] * X);
                r0[o + k] = dr[0];
                r1[o + k] = dr[1];
                r0[o + 3 + k] = Jc(0, k);
                r1[o + 3 + k] = Jc(1, k);
            }
        }
        return STATUS_OK;
    }

    /** The chain rule of second order through X -> camera frame (linear) -> (x, y) = (X0/X2, X1/X2) -> the
    distortion D -> the tilt h -> the camera matrix Ja (linear), for the weighted sum f = w^T (u, v): with the
    weights wt = Jt^T Ja^T w on D's components, d2f/da2 = Jd^T (sum_r (Ja^T w)_r d2h_r/de2) Jd + sum_c wt_c d2D_c/da2
    and df/da = Jd^T wt; through the perspective division (d2x/dXc0 dXc2 = -1/z^2, d2x/dXc2^2 = 2x/z^2, the same
    for y) that is, with d2f/da2 = [a b; b c], g = df/da,
    Hc = [a, b, -(a x + b y) - g0; b, c, -(b x + c y) - g1; ., ., a x^2 + 2 b x y + c y^2 + 2 (x g0 + y g1)] / z^2,
    and H = R^T Hc R. The status checks are projectPoint()'s, but its pixel is not formed. */
    int projectPointHessian(int view, const Vec3d& X, const Vec2d& w, Matx33d& hessian) const CV_OVERRIDE
    {
        const View& V = viewAt(view);
        double iz = 0, x = 0, y = 0;
        const int st = normalizedPoint(V, X, iz, x, y);
        if (st != STATUS_OK)
            return st;
        DistTerms d;
        Matx22d Jd;
        distort(V, x, y, d, &Jd);
        if (V.checkFold && !(Jd(0, 0) * Jd(1, 1) - Jd(0, 1) * Jd(1, 0) > 0))
            return STATUS_DISTORTION_FOLD;
        return weightedHessian(V, iz, x, y, d, Jd, w, hessian);
    }

    /** A radialOnly view shares the normalized point and the distortion terms between the projection and its
    Hessian (projectRadial()'s and projectPointHessian()'s arithmetic, so the same values); another view calls
    the two. */
    int projectPointWithHessian(int view, const Vec3d& X, const Vec2d& observed, const Vec2d& c, Vec2d& r,
                                Matx23d& Rx, Matx33d& hessian) const CV_OVERRIDE
    {
        const View& V = viewAt(view);
        Vec2d proj;
        Matx23d dy;
        if (!V.radialOnly)
        {
            const int st = projectPoint(view, X, proj, &dy, 0);
            if (st != STATUS_OK)
                return st;
            whitenedResidual(proj, dy, observed, c, r, Rx);
            return projectPointHessian(view, X, Vec2d(c[0] * r[0], c[1] * r[1]), hessian);
        }
        double iz = 0, x = 0, y = 0;
        int st = normalizedPoint(V, X, iz, x, y);
        if (st != STATUS_OK)
            return st;
        DistTerms d;
        Matx22d Jd;
        distort(V, x, y, d, &Jd);
        if ((st = radialPixel(V, iz, x, y, d.xd0, d.yd0, Jd, proj, &dy)) != STATUS_OK)
            return st;
        whitenedResidual(proj, dy, observed, c, r, Rx);
        return weightedHessian(V, iz, x, y, d, Jd, Vec2d(c[0] * r[0], c[1] * r[1]), hessian);
    }

    /** A view with only k1 k2 k3 maps the disc r < r* one-to-one onto the disc r_d < r_d(r*) (radialFoldR2()), and
    backprojectPoint()'s Newton iteration, kept inside it, converges there: certain for a pixel whose distorted
    normalized radius is within kCertainFoldShare of r_d(r*) (away from where dr_d/dr vanishes) and below
    kCertainRadius (the far field of a monotonic distortion is left to the iteration); test_models_pinhole.cpp
    back-projects a dense grid of such pixels for a folding and a monotonic view. The test is backprojectPoint()'s
    own first steps. */
    bool backprojectsCertainly(int view, const Vec2d& imagePoint) const CV_OVERRIDE
    {
        const double kCertainFoldShare = 0.9, kCertainRadius = 1.0;
        const View& V = viewAt(view);
        if (!V.radialOnly)
            return false;
        const ViewParams& p = V.p;
        const double yd = (imagePoint[1] - p.cy) / p.fy;
        const double xd = (imagePoint[0] - p.cx - p.skew * yd) / p.fx;
        const double rd2 = xd * xd + yd * yd, limit = std::min(kCertainRadius, kCertainFoldShare * V.foldRd);
        return rd2 < limit * limit;  // false for a NaN
    }

    //! normalizedPoint()'s depth and fold tests, the latter as x^2 + y^2 < r*^2 z^2 (no division).
    bool imagesPoint(int view, const Vec3d& X) const CV_OVERRIDE
    {
        const View& V = viewAt(view);
        const Vec3d xc = V.R * X + V.p.t;
        return xc[2] > 0 && xc[0] * xc[0] + xc[1] * xc[1] < V.foldR2 * (xc[2] * xc[2]);
    }

    int backprojectPoint(int view, const Vec2d& imagePoint, Ray& ray, Matx<double, 6, 2>* dImage,
                         double* dParams) const CV_OVERRIDE
    {
        const View& V = viewAt(view);
        const ViewParams& p = V.p;
        if (!(std::isfinite(imagePoint[0]) && std::isfinite(imagePoint[1])))
            return STATUS_INVALID_INPUT;
        const bool needJ = dImage || dParams;
        // 1. undo the camera matrix
        const double yd = (imagePoint[1] - p.cy) / p.fy;
        const double xd = (imagePoint[0] - p.cx - p.skew * yd) / p.fx;
        // 2. undo the tilt (an exact homography)
        double xd0 = xd, yd0 = yd;
        Matx22d Jti = Matx22d::eye();  // d(xd0,yd0)/d(xd,yd)
        if (V.tilted)
        {
            Vec3d qi;
            const Vec2d a = applyHomography(V.invTilt, xd, yd, qi, needJ ? &Jti : 0);
            if (!(qi[2] > 0))
                return STATUS_DISTORTION_FOLD;  // the image of no point in front of the tilted sensor
            xd0 = a[0];
            yd0 = a[1];
        }
        // A purely radial distortion maps the disc r < r* one-to-one onto the disc of radius r_d(r*): a pixel
        // outside it is the image of no direction on the branch that contains the image centre.
        const double rd2 = xd0 * xd0 + yd0 * yd0;
        if (!V.nonRadial && !(rd2 < V.foldRd * V.foldRd))
            return STATUS_DISTORTION_FOLD;
        // 3. undo the distortion: Newton's method on D(x, y) = (xd0, yd0), started at (xd0, yd0) (pulled
        // inside the disc r < r* if needed) and kept inside it by halving any step that leaves it.
        const double tol = std::max(V.undistortTol, 8 * DBL_EPSILON * (1 + std::abs(xd0) + std::abs(yd0)));
        double x = xd0, y = yd0;
        if (!(rd2 < V.foldR2))
        {
            const double shrink = std::sqrt(0.5 * V.foldR2 / rd2);
            x *= shrink;
            y *= shrink;
        }
        DistTerms d;
        Matx22d Jd;
        bool converged = false;
        for (int it = 0; it < kUndistortMaxIter; ++it)
        {
            distort(V, x, y, d, &Jd);
            const double ex = d.xd0 - xd0, ey = d.yd0 - yd0;
            if (std::max(std::abs(ex), std::abs(ey)) <= tol)
            {
                converged = true;
                break;
            }
            const double det = Jd(0, 0) * Jd(1, 1) - Jd(0, 1) * Jd(1, 0);
            if (!(std::abs(det) > 0))
                break;
            double sx = (Jd(1, 1) * ex - Jd(0, 1) * ey) / det, sy = (Jd(0, 0) * ey - Jd(1, 0) * ex) / det;
            // Near a pole of the rational factor |Jd| grows like 1/(r* - r)^2: rounding (x, y) to doubles alone
            // leaves a residual |Jd| ulp(x, y) above tol. A Newton step of a few ulps of (x, y) is that rounding:
            // the point is converged to those ulps. The residual must still be small (1e-8 relative): a few ulps
            // from the pole itself the step is tiny too, but the residual there is huge.
            if (std::max(std::abs(sx), std::abs(sy)) <= 4 * DBL_EPSILON * (std::abs(x) + std::abs(y)) &&
                std::max(std::abs(ex), std::abs(ey)) <= 1e-8 * (1 + std::abs(xd0) + std::abs(yd0)))
            {
                converged = true;
                break;
            }
            for (int h = 0; h < 60 && !((x - sx) * (x - sx) + (y - sy) * (y - sy) < V.foldR2); ++h)
            {
                sx *= 0.5;
                sy *= 0.5;
            }
            x -= sx;
            y -= sy;
            if (!(std::abs(x) + std::abs(y) <= kUndistortMaxNorm))
                break;  // diverged (or NaN)
        }
        if (!converged)
            return STATUS_NO_CONVERGENCE;
        // Accept only the branch of the distortion that contains the image centre: inside the fold radius, the
        // map keeps its orientation (det > 0, which the tangential / thin-prism terms may break) and does not
        // fold the point through the axis (radial factor > 0).
        const double detD = Jd(0, 0) * Jd(1, 1) - Jd(0, 1) * Jd(1, 0);
        if (!(x * x + y * y < V.foldR2) || !(detD > 0) || !(d.g > 0))
            return STATUS_DISTORTION_FOLD;
        // 4. the ray
        const Matx33d Rt = V.R.t();
        const Vec3d w = Rt * Vec3d(x, y, 1);
        const double nw = std::sqrt(w.dot(w));
        const Vec3d v = w * (1. / nw);
        ray.c = V.centre;
        ray.v = v;
        if (!needJ)
            return STATUS_OK;

        const Matx33d Pv = (Matx33d::eye() - v * v.t()) * (1. / nw);  // dv/dw
        const Matx32d dvdxy = Pv * Matx32d(Rt(0, 0), Rt(0, 1), Rt(1, 0), Rt(1, 1), Rt(2, 0), Rt(2, 1));
        const Matx22d JdInv = Jd.inv(DECOMP_LU);                      // d(x,y)/d(xd0,yd0)
        const Matx32d Jv = dvdxy * (JdInv * Jti);                      // dv/d(xd,yd)
        const double ifx = 1. / p.fx, ify = 1. / p.fy;
        if (dImage)
        {
            const Matx22d Ainv(ifx, -p.skew * ifx * ify, 0, ify);      // d(xd,yd)/d(u,v)
            const Matx32d dv = Jv * Ainv;
            *dImage = Matx<double, 6, 2>::zeros();
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 2; ++c)
                    (*dImage)(3 + r, c) = dv(r, c);
        }
        if (dParams)
        {
            const int np = numParams_;
            std::fill(dParams, dParams + 6 * np, 0.);
            double* rows[6];
            for (int r = 0; r < 6; ++r)
                rows[r] = dParams + r * np + V.offset;
            const auto putV = [&](int col, const Vec3d& dv) {
                for (int r = 0; r < 3; ++r) rows[3 + r][col] = dv[r];
            };
            // camera matrix: d(xd,yd)/d(fx, fy, cx, cy, skew)
            const Vec2d dA[5] = {Vec2d(-xd * ifx, 0), Vec2d(p.skew * yd * ifx * ify, -yd * ify), Vec2d(-ifx, 0),
                                 Vec2d(p.skew * ifx * ify, -ify), Vec2d(-yd * ifx, 0)};
            for (int j = 0; j < 5; ++j)
                putV(j, Jv * dA[j]);
            // distortion coefficients (implicit function theorem on D(x; k) = (xd0, yd0))
            const int nRadial = std::min(p.numDist, 12);
            for (int j = 0; j < nRadial; ++j)
                putV(5 + j, dvdxy * (JdInv * -distortionPartial(j, d)));
            if (p.numDist == 14)
            {
                // h(xd0; tau) = (xd, yd) held fixed: d(xd0)/dtau = -Jt^-1 dh/dtau = -Jti dh/dtau
                Vec3d q;
                applyHomography(V.tilt, xd0, yd0, q, 0);
                putV(17, dvdxy * (JdInv * (Jti * -tiltPartial(V.dTiltX, xd0, yd0, q))));
                putV(18, dvdxy * (JdInv * (Jti * -tiltPartial(V.dTiltY, xd0, yd0, q))));
            }
            // pose: c = -R^T t, v = normalize(R^T m)
            const int o = 5 + p.numDist;
            const Vec3d m(x, y, 1);
            for (int k = 0; k < 3; ++k)
            {
                for (int r = 0; r < 3; ++r)
                {
                    rows[r][o + k] = V.dCentre[k][r];
                    rows[r][o + 3 + k] = -Rt(r, k);
                }
                putV(o + k, Pv * (V.dR[k].t() * m));
            }
        }
        return STATUS_OK;
    }

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        fs << "model" << "pinhole_rig";
        fs << "views" << "[";
        for (int i = 0; i < numViews(); ++i)
        {
            const View& V = views_[i];
            const Mat D = V.p.numDist ? distCoeffs(i) : Mat(1, 0, CV_64F);
            fs << "{";
            fs << "image_width" << V.p.size.width << "image_height" << V.p.size.height;
            fs << "camera_matrix" << cameraMatrix(i);
            fs << "distortion_coefficients" << D;
            fs << "rotation" << Mat(V.R);
            fs << "translation" << Mat(V.p.t);
            fs << "}";
        }
        fs << "]";
    }

    //! The module's format at the root of the file (see detail::saveAtRoot).
    void save(const String& filename) const CV_OVERRIDE { detail::saveAtRoot(*this, filename); }

    void read(const FileNode& fn) CV_OVERRIDE
    {
        if (!fn.isMap())
            detail::fileError(Error::StsParseError, String(), "a pinhole rig must be a map with the nodes model and "
                                                              "views, got " + detail::describeNode(fn));
        const char* const type = "the string \"pinhole_rig\"";
        const FileNode m = detail::requireNode(String(), fn, "model", "model", type);
        if (!m.isString() || (String)m != "pinhole_rig")
            detail::wrongNode(String(), m, "model", type);
        const FileNode vs = fn["views"];
        if (!vs.isSeq() || vs.size() == 0)
            detail::wrongNode(String(), vs, "views", "a non-empty sequence of maps (one per view)");
        std::vector<ViewParams> params;
        for (int i = 0; i < (int)vs.size(); ++i)
            params.push_back(readView(vs[i], format("views[%d]", i)));
        setViews(params);
    }

private:
    const View& viewAt(int view) const
    {
        if ((unsigned)view >= views_.size())
            CV_Error(Error::StsOutOfRange, format("view must be in [0, %d), got %d", (int)views_.size(), view));
        return views_[view];
    }

    //! The error of withParams(k) for parameters that assignParams() rejects, naming the first bad entry.
    CV_NORETURN void throwInvalidParams(const double* k) const
    {
        const std::vector<String> names = paramNames();
        for (int i = 0; i < numParams_; ++i)
            if (!std::isfinite(k[i]))
                CV_Error(Error::StsBadArg, format("params[%d] (%s) must be finite, got %g", i, names[i].c_str(), k[i]));
        for (const View& V : views_)
        {
            const int o = V.offset;
            for (int j = 0; j < 2; ++j)
                if (!(k[o + j] > 0))
                    CV_Error(Error::StsBadArg, format("params[%d] (%s) must be positive, got %g", o + j,
                                                      names[o + j].c_str(), k[o + j]));
            if (V.p.numDist == 14)
                for (int j = 12; j < 14; ++j)
                    checkTilt(k[o + 5 + j], format("params[%d] (%s)", o + 5 + j, names[o + 5 + j].c_str()));
        }
        CV_Error(Error::StsInternal, "params rejected without a reason");
    }

    void setViews(const std::vector<ViewParams>& params)
    {
        std::vector<View> views;
        views.reserve(params.size());
        int offset = 0;
        for (const ViewParams& p : params)
        {
            views.push_back(makeView(p, offset));
            offset += 11 + p.numDist;
        }
        views_.swap(views);
        numParams_ = offset;
    }

    std::vector<View> views_;
    int numParams_ = 0;
};

}  // namespace

Ptr<PinholeRigModel> PinholeRigModel::create(InputArray cameraMatrix1, InputArray distCoeffs1,
                                             InputArray cameraMatrix2, InputArray distCoeffs2,
                                             const Size& imageSize, InputArray R, InputArray T)
{
    std::vector<ViewParams> p(2);
    checkImageSize(imageSize, "imageSize");
    parseCameraMatrix(cameraMatrix1.getMat(), "cameraMatrix1", p[0]);
    parseDistortion(distCoeffs1.getMat(), "distCoeffs1", p[0]);
    parseCameraMatrix(cameraMatrix2.getMat(), "cameraMatrix2", p[1]);
    parseDistortion(distCoeffs2.getMat(), "distCoeffs2", p[1]);
    if (R.empty())
        CV_Error(Error::StsBadArg, "R must be a 3x3 rotation matrix or a 3x1 rotation vector, got an empty matrix");
    if (T.empty())
        CV_Error(Error::StsBadArg, "T must be a 3x1 translation vector (mm), got an empty matrix");
    p[1].rvec = parseRotation(R.getMat(), "R");
    p[1].t = parseTranslation(T.getMat(), "T");
    p[0].size = p[1].size = imageSize;
    return makePtr<PinholeRigModel_Impl>(p);
}

Ptr<PinholeRigModel> PinholeRigModel::createMultiView(InputArrayOfArrays cameraMatrices, InputArrayOfArrays distCoeffs,
                                                      const std::vector<Size>& imageSizes, InputArrayOfArrays rvecs,
                                                      InputArrayOfArrays tvecs)
{
    const std::vector<Mat> A = listOf(cameraMatrices), D = listOf(distCoeffs), Rv = listOf(rvecs), Tv = listOf(tvecs);
    const int n = (int)A.size();
    if (n < 1)
        CV_Error(Error::StsBadArg, "cameraMatrices must hold at least one 3x3 camera matrix, got none");
    if (!D.empty() && (int)D.size() != n)
        CV_Error(Error::StsBadArg, format("distCoeffs must have one entry per view (%d) or none, got %d", n, (int)D.size()));
    if (!imageSizes.empty() && (int)imageSizes.size() != n)
        CV_Error(Error::StsBadArg, format("imageSizes must have one entry per view (%d) or none, got %d", n,
                                          (int)imageSizes.size()));
    if ((int)Rv.size() != n)
        CV_Error(Error::StsBadArg, format("rvecs must have one entry per view (%d), got %d", n, (int)Rv.size()));
    if ((int)Tv.size() != n)
        CV_Error(Error::StsBadArg, format("tvecs must have one entry per view (%d), got %d", n, (int)Tv.size()));
    std::vector<ViewParams> p(n);
    for (int i = 0; i < n; ++i)
    {
        parseCameraMatrix(A[i], format("cameraMatrices[%d]", i), p[i]);
        if (!D.empty())
            parseDistortion(D[i], format("distCoeffs[%d]", i), p[i]);
        if (!imageSizes.empty())
        {
            checkImageSize(imageSizes[i], format("imageSizes[%d]", i));
            p[i].size = imageSizes[i];
        }
        p[i].rvec = parseRotation(Rv[i], format("rvecs[%d]", i));
        p[i].t = parseTranslation(Tv[i], format("tvecs[%d]", i));
    }
    return makePtr<PinholeRigModel_Impl>(p);
}

Ptr<PinholeRigModel> PinholeRigModel::create()
{
    return makePtr<PinholeRigModel_Impl>();
}

}  // namespace stereo_uncertainty
}  // namespace cv
