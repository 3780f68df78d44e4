// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Geometric measurements r(x^1, ..., x^M) of section 2 of Gorevoy et al. 2018 (value, analytic gradient,
// interval evaluation with the interval arithmetic of interval_arithmetic.cpp).
#include "precomp.hpp"
#include "array_utils.hpp"
#include "measurement_range.hpp"

namespace cv {
namespace stereo_uncertainty {

String measurementStatusName(int status)
{
    switch (status)
    {
    case MEASUREMENT_DEGENERATE: return "degenerate";
    case MEASUREMENT_UNBOUNDED: return "unbounded";
    case MEASUREMENT_NOT_FINITE: return "not_finite";
    default: return statusName(status);
    }
}

// ---- the base class -----------------------------------------------------------------------------------

const double Measurement::kNumericStep = 1e-6;

bool Measurement::acceptsNumPoints(int m) const { return m == numPoints(); }

String Measurement::unit() const { return "mm"; }

int Measurement::gradient(const double* points, int n, double* grad) const
{
    std::vector<double> x(points, points + 3 * n);
    for (int i = 0; i < 3 * n; ++i)
    {
        const double h = kNumericStep * std::max(1.0, std::abs(points[i]));
        double rp, rm;
        x[i] = points[i] + h;
        const int sp = value(x.data(), n, rp);
        x[i] = points[i] - h;
        const int sm = value(x.data(), n, rm);
        x[i] = points[i];
        if (sp != MEASUREMENT_OK || sm != MEASUREMENT_OK)
            return MEASUREMENT_DEGENERATE;
        grad[i] = (rp - rm) / (2 * h);
    }
    return MEASUREMENT_OK;
}

int Measurement::intervalValue(const ia::AffineForm*, int, ia::Interval&) const
{
    CV_Error(Error::StsNotImplemented,
             format("measurement '%s' has no intervalValue(): ANALYSIS_INTERVAL needs it (ANALYSIS_MOMENTS and "
                    "ANALYSIS_ELLIPSOID need only value() and gradient())", kind().c_str()));
}

String Measurement::degeneracy(const double* points, int n) const
{
    double r;
    if (value(points, n, r) != MEASUREMENT_OK)
        return format("the %s measurement is not defined at these points (value() failed)", kind().c_str());
    std::vector<double> g(3 * n);
    if (gradient(points, n, g.data()) != MEASUREMENT_OK)
        return format("the %s measurement is not differentiable at these points (gradient() failed)", kind().c_str());
    return String();
}

int Measurement::evaluate(InputArray points, double& r, OutputArray grad) const
{
    const Mat X = detail::toPointMatrix(points, 3, "points");
    if (!acceptsNumPoints(X.rows))
        CV_Error(Error::StsBadSize, format("points: the %s measurement does not take %d points (it takes %d%s)",
                                           kind().c_str(), X.rows, numPoints(), acceptsNumPoints(numPoints() + 1) ? " or more" : ""));
    detail::checkFinite(X, "points");
    const int st = value(X.ptr<double>(), X.rows, r);
    if (st != MEASUREMENT_OK)
        return st;
    if (grad.needed())
    {
        grad.create(1, 3 * X.rows, CV_64F);
        Mat g = grad.getMat();
        return gradient(X.ptr<double>(), X.rows, g.ptr<double>());
    }
    return MEASUREMENT_OK;
}

// ---- built-in measurements ----------------------------------------------------------------------------

namespace {

typedef Vec3d V3;

inline V3 pointAt(const double* x, int j) { return V3(x[3 * j], x[3 * j + 1], x[3 * j + 2]); }
inline void put(double* g, int j, const V3& v)
{
    g[3 * j] = v[0];
    g[3 * j + 1] = v[1];
    g[3 * j + 2] = v[2];
}
inline void add(double* g, int j, const V3& v)
{
    g[3 * j] += v[0];
    g[3 * j + 1] += v[1];
    g[3 * j + 2] += v[2];
}

/** Relative tolerance of the degeneracy tests: two points coincide when |a - b| <= kDegenerate (|a| + |b|)
(infinity norms); vectors are parallel when |u x v| <= kDegenerate |u| |v|; a distance is zero when it is at
most kDegenerate times the scale of the points. 1e-12 is ~5000 ulps: rounding alone never reaches it at a
genuinely non-degenerate configuration, and configurations closer than that have no usable gradient. */
const double kDegenerate = 1e-12;

inline double infNorm(const V3& v) { return std::max(std::abs(v[0]), std::max(std::abs(v[1]), std::abs(v[2]))); }

inline bool coincide(const V3& a, const V3& b) { return cv::norm(a - b) <= kDegenerate * (infNorm(a) + infNorm(b)); }

inline bool parallel(const V3& u, const V3& v) { return cv::norm(u.cross(v)) <= kDegenerate * cv::norm(u) * cv::norm(v); }

// Interval helpers on affine coordinates.
typedef ia::Interval I;
struct IV3
{
    I c[3];
};

inline IV3 differenceRange(const ia::AffineForm* x, int j, int k)  // exact range of x_j - x_k
{
    IV3 d;
    for (int a = 0; a < 3; ++a)
        d.c[a] = (x[3 * j + a] - x[3 * k + a]).range();
    return d;
}
inline I dotI(const IV3& u, const IV3& v) { return u.c[0] * v.c[0] + u.c[1] * v.c[1] + u.c[2] * v.c[2]; }
inline I norm2I(const IV3& u) { return ia::sqr(u.c[0]) + ia::sqr(u.c[1]) + ia::sqr(u.c[2]); }
inline IV3 crossI(const IV3& u, const IV3& v)
{
    IV3 c;
    c.c[0] = u.c[1] * v.c[2] - u.c[2] * v.c[1];
    c.c[1] = u.c[2] * v.c[0] - u.c[0] * v.c[2];
    c.c[2] = u.c[0] * v.c[1] - u.c[1] * v.c[0];
    return c;
}
inline int boundedStatus(const I& r) { return r.isBounded() ? MEASUREMENT_OK : MEASUREMENT_UNBOUNDED; }

String pointsCoincide(int j, int k) { return format("points %d and %d coincide", j + 1, k + 1); }

// -- segment length --

class SegmentLengthImpl CV_FINAL : public SegmentLength, public detail::ExactSegmentRange
{
public:
    int numPoints() const CV_OVERRIDE { return 2; }
    String kind() const CV_OVERRIDE { return "length"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.SegmentLength"; }
    int value(const double* x, int, double& r) const CV_OVERRIDE
    {
        r = cv::norm(pointAt(x, 1) - pointAt(x, 0));
        return MEASUREMENT_OK;
    }
    int gradient(const double* x, int, double* g) const CV_OVERRIDE
    {
        const V3 a = pointAt(x, 0), b = pointAt(x, 1);
        if (coincide(a, b))
            return MEASUREMENT_DEGENERATE;
        const V3 d = (b - a) / cv::norm(b - a);
        put(g, 0, -d);
        put(g, 1, d);
        return MEASUREMENT_OK;
    }
    int intervalValue(const ia::AffineForm* x, int, ia::Interval& r) const CV_OVERRIDE
    {
        r = ia::sqrt(norm2I(differenceRange(x, 1, 0)));
        return MEASUREMENT_OK;
    }
    String degeneracy(const double* x, int) const CV_OVERRIDE
    {
        return coincide(pointAt(x, 0), pointAt(x, 1)) ? pointsCoincide(0, 1) + " (a segment of zero length has no gradient)"
                                                      : String();
    }
};

// -- polyline length --

class PolylineLengthImpl CV_FINAL : public PolylineLength
{
public:
    int numPoints() const CV_OVERRIDE { return 2; }
    bool acceptsNumPoints(int m) const CV_OVERRIDE { return m >= 2; }
    String kind() const CV_OVERRIDE { return "polyline"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.PolylineLength"; }
    int value(const double* x, int n, double& r) const CV_OVERRIDE
    {
        r = 0;
        for (int j = 0; j + 1 < n; ++j)
            r += cv::norm(pointAt(x, j + 1) - pointAt(x, j));
        return MEASUREMENT_OK;
    }
    int gradient(const double* x, int n, double* g) const CV_OVERRIDE
    {
        std::fill(g, g + 3 * n, 0.0);
        for (int j = 0; j + 1 < n; ++j)
        {
            const V3 a = pointAt(x, j), b = pointAt(x, j + 1);
            if (coincide(a, b))
                return MEASUREMENT_DEGENERATE;
            const V3 d = (b - a) / cv::norm(b - a);
            add(g, j, -d);
            add(g, j + 1, d);
        }
        return MEASUREMENT_OK;
    }
    int intervalValue(const ia::AffineForm* x, int n, ia::Interval& r) const CV_OVERRIDE
    {
        r = I(0.0);
        for (int j = 0; j + 1 < n; ++j)
            r = r + ia::sqrt(norm2I(differenceRange(x, j + 1, j)));
        return MEASUREMENT_OK;
    }
    String degeneracy(const double* x, int n) const CV_OVERRIDE
    {
        for (int j = 0; j + 1 < n; ++j)
            if (coincide(pointAt(x, j), pointAt(x, j + 1)))
                return pointsCoincide(j, j + 1) + " (a piece of zero length has no gradient)";
        return String();
    }
};

// -- triangle area --

class TriangleAreaImpl CV_FINAL : public TriangleArea
{
public:
    int numPoints() const CV_OVERRIDE { return 3; }
    String kind() const CV_OVERRIDE { return "area"; }
    String unit() const CV_OVERRIDE { return "mm^2"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.TriangleArea"; }
    int value(const double* x, int, double& r) const CV_OVERRIDE
    {
        const V3 a = pointAt(x, 0);
        r = 0.5 * cv::norm((pointAt(x, 1) - a).cross(pointAt(x, 2) - a));
        return MEASUREMENT_OK;
    }
    int gradient(const double* x, int, double* g) const CV_OVERRIDE
    {
        const V3 a = pointAt(x, 0), u = pointAt(x, 1) - a, v = pointAt(x, 2) - a;
        if (parallel(u, v))
            return MEASUREMENT_DEGENERATE;
        const V3 n = u.cross(v), nh = n / cv::norm(n);
        // d|n| = nh . (du x v + u x dv) = du . (v x nh) + dv . (nh x u)
        const V3 gu = 0.5 * v.cross(nh), gv = 0.5 * nh.cross(u);
        put(g, 0, -(gu + gv));
        put(g, 1, gu);
        put(g, 2, gv);
        return MEASUREMENT_OK;
    }
    int intervalValue(const ia::AffineForm* x, int, ia::Interval& r) const CV_OVERRIDE
    {
        r = 0.5 * ia::sqrt(norm2I(crossI(differenceRange(x, 1, 0), differenceRange(x, 2, 0))));
        return MEASUREMENT_OK;
    }
    String degeneracy(const double* x, int) const CV_OVERRIDE
    {
        const V3 a = pointAt(x, 0), b = pointAt(x, 1), c = pointAt(x, 2);
        if (coincide(a, b)) return pointsCoincide(0, 1) + " (a triangle of zero area has no gradient)";
        if (coincide(a, c)) return pointsCoincide(0, 2) + " (a triangle of zero area has no gradient)";
        if (coincide(b, c)) return pointsCoincide(1, 2) + " (a triangle of zero area has no gradient)";
        if (parallel(b - a, c - a)) return "points 1, 2, 3 are collinear (a triangle of zero area has no gradient)";
        return String();
    }
};

// -- point-to-line distance: point 1, line through points 2 and 3 --

class PointLineDistanceImpl CV_FINAL : public PointLineDistance
{
public:
    int numPoints() const CV_OVERRIDE { return 3; }
    String kind() const CV_OVERRIDE { return "point-line"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.PointLineDistance"; }
    int value(const double* x, int, double& r) const CV_OVERRIDE
    {
        const V3 p = pointAt(x, 0), a = pointAt(x, 1), b = pointAt(x, 2);
        if (coincide(a, b))
            return MEASUREMENT_DEGENERATE;
        const V3 w = b - a;
        r = cv::norm((p - a).cross(w)) / cv::norm(w);
        return MEASUREMENT_OK;
    }
    int gradient(const double* x, int, double* g) const CV_OVERRIDE
    {
        const V3 p = pointAt(x, 0), a = pointAt(x, 1), b = pointAt(x, 2);
        if (coincide(a, b))
            return MEASUREMENT_DEGENERATE;
        const V3 u = p - a, w = b - a, c = u.cross(w);
        const double lw = cv::norm(w), lc = cv::norm(c);
        if (lc <= kDegenerate * cv::norm(u) * lw)
            return MEASUREMENT_DEGENERATE;  // the point is on the line
        const double r = lc / lw;
        const V3 ch = c / lc, wh = w / lw;
        // r = |u x w| / |w|: dr = (ch . (du x w + u x dw)) / |w| - r (wh . dw) / |w|
        const V3 gu = w.cross(ch) / lw, gw = ch.cross(u) / lw - r * wh / lw;
        put(g, 0, gu);
        put(g, 1, -(gu + gw));
        put(g, 2, gw);
        return MEASUREMENT_OK;
    }
    int intervalValue(const ia::AffineForm* x, int, ia::Interval& r) const CV_OVERRIDE
    {
        const IV3 u = differenceRange(x, 0, 1), w = differenceRange(x, 2, 1);
        r = ia::sqrt(norm2I(crossI(u, w))) / ia::sqrt(norm2I(w));
        return boundedStatus(r);
    }
    String degeneracy(const double* x, int) const CV_OVERRIDE
    {
        const V3 p = pointAt(x, 0), a = pointAt(x, 1), b = pointAt(x, 2);
        if (coincide(a, b))
            return pointsCoincide(1, 2) + " (they define no line)";
        if (cv::norm((p - a).cross(b - a)) <= kDegenerate * cv::norm(p - a) * cv::norm(b - a))
            return "point 1 is on the line through points 2 and 3 (a zero distance has no gradient)";
        return String();
    }
};

// -- point-to-plane distance: point 1, plane through points 2, 3, 4 --

class PointPlaneDistanceImpl CV_FINAL : public PointPlaneDistance
{
public:
    int numPoints() const CV_OVERRIDE { return 4; }
    String kind() const CV_OVERRIDE { return "point-plane"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.PointPlaneDistance"; }
    int value(const double* x, int, double& r) const CV_OVERRIDE
    {
        const V3 p = pointAt(x, 0), a = pointAt(x, 1), u = pointAt(x, 2) - a, v = pointAt(x, 3) - a;
        if (parallel(u, v))
            return MEASUREMENT_DEGENERATE;
        const V3 n = u.cross(v);
        r = std::abs(n.dot(p - a)) / cv::norm(n);
        return MEASUREMENT_OK;
    }
    int gradient(const double* x, int, double* g) const CV_OVERRIDE
    {
        const V3 p = pointAt(x, 0), a = pointAt(x, 1), u = pointAt(x, 2) - a, v = pointAt(x, 3) - a, q = p - a;
        if (parallel(u, v))
            return MEASUREMENT_DEGENERATE;
        const V3 n = u.cross(v);
        const double ln = cv::norm(n), s = n.dot(q);
        if (std::abs(s) <= kDegenerate * ln * cv::norm(q))
            return MEASUREMENT_DEGENERATE;  // the point is on the plane
        // r = |s| / |n|, s = n . q: dr = t (dn . e + n . dq), t = sign(s) / |n|, e = q - (s / |n|^2) n;
        // dn . e = du . (v x e) + dv . (e x u).
        const double t = (s > 0 ? 1.0 : -1.0) / ln;
        const V3 e = q - (s / (ln * ln)) * n;
        const V3 gq = t * n, gu = t * v.cross(e), gv = t * e.cross(u);
        put(g, 0, gq);
        put(g, 1, -(gq + gu + gv));
        put(g, 2, gu);
        put(g, 3, gv);
        return MEASUREMENT_OK;
    }
    int intervalValue(const ia::AffineForm* x, int, ia::Interval& r) const CV_OVERRIDE
    {
        const IV3 q = differenceRange(x, 0, 1), u = differenceRange(x, 2, 1), v = differenceRange(x, 3, 1);
        const IV3 n = crossI(u, v);
        r = ia::abs(dotI(n, q)) / ia::sqrt(norm2I(n));
        return boundedStatus(r);
    }
    String degeneracy(const double* x, int) const CV_OVERRIDE
    {
        const V3 p = pointAt(x, 0), a = pointAt(x, 1), b = pointAt(x, 2), c = pointAt(x, 3);
        if (coincide(a, b)) return pointsCoincide(1, 2) + " (they define no plane)";
        if (coincide(a, c)) return pointsCoincide(1, 3) + " (they define no plane)";
        if (coincide(b, c)) return pointsCoincide(2, 3) + " (they define no plane)";
        if (parallel(b - a, c - a)) return "points 2, 3, 4 are collinear (they define no plane)";
        const V3 n = (b - a).cross(c - a);
        if (std::abs(n.dot(p - a)) <= kDegenerate * cv::norm(n) * cv::norm(p - a))
            return "point 1 is on the plane through points 2, 3, 4 (a zero distance has no gradient)";
        return String();
    }
};

// -- angle between two segments --

class AngleBetweenSegmentsImpl CV_FINAL : public AngleBetweenSegments
{
public:
    explicit AngleBetweenSegmentsImpl(int m) : m_(m) {}
    int numPoints() const CV_OVERRIDE { return m_; }
    String kind() const CV_OVERRIDE { return "angle"; }
    String unit() const CV_OVERRIDE { return "rad"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.AngleBetweenSegments"; }

    int value(const double* x, int, double& r) const CV_OVERRIDE
    {
        V3 u, v;
        if (!directions(x, u, v))
            return MEASUREMENT_DEGENERATE;
        r = std::atan2(cv::norm(u.cross(v)), u.dot(v));
        return MEASUREMENT_OK;
    }
    int gradient(const double* x, int, double* g) const CV_OVERRIDE
    {
        V3 u, v;
        if (!directions(x, u, v) || parallel(u, v))
            return MEASUREMENT_DEGENERATE;
        // theta = acos(u.v / |u||v|): dtheta/du = ((u.v) u / |u|^2 - v) / |u x v|, and symmetrically for v.
        const double c = cv::norm(u.cross(v)), d = u.dot(v);
        const V3 gu = (d / u.dot(u) * u - v) / c, gv = (d / v.dot(v) * v - u) / c;
        std::fill(g, g + 3 * m_, 0.0);
        if (m_ == 3)
        {
            put(g, 0, gu);
            put(g, 1, -(gu + gv));
            put(g, 2, gv);
        }
        else
        {
            put(g, 0, -gu);
            put(g, 1, gu);
            put(g, 2, -gv);
            put(g, 3, gv);
        }
        return MEASUREMENT_OK;
    }
    int intervalValue(const ia::AffineForm* x, int, ia::Interval& r) const CV_OVERRIDE
    {
        const IV3 u = m_ == 3 ? differenceRange(x, 0, 1) : differenceRange(x, 1, 0);
        const IV3 v = m_ == 3 ? differenceRange(x, 2, 1) : differenceRange(x, 3, 2);
        r = ia::atan2(ia::sqrt(norm2I(crossI(u, v))), dotI(u, v));
        return MEASUREMENT_OK;
    }
    String degeneracy(const double* x, int) const CV_OVERRIDE
    {
        if (m_ == 3)
        {
            if (coincide(pointAt(x, 0), pointAt(x, 1))) return pointsCoincide(0, 1) + " (a side of zero length has no direction)";
            if (coincide(pointAt(x, 2), pointAt(x, 1))) return pointsCoincide(2, 1) + " (a side of zero length has no direction)";
        }
        else
        {
            if (coincide(pointAt(x, 0), pointAt(x, 1))) return pointsCoincide(0, 1) + " (a segment of zero length has no direction)";
            if (coincide(pointAt(x, 2), pointAt(x, 3))) return pointsCoincide(2, 3) + " (a segment of zero length has no direction)";
        }
        V3 u, v;
        directions(x, u, v);
        if (parallel(u, v))
            return "the segments are parallel (an angle of 0 or pi has no gradient)";
        return String();
    }

private:
    bool directions(const double* x, V3& u, V3& v) const
    {
        if (m_ == 3)
        {
            const V3 o = pointAt(x, 1);
            if (coincide(pointAt(x, 0), o) || coincide(pointAt(x, 2), o))
                return false;
            u = pointAt(x, 0) - o;
            v = pointAt(x, 2) - o;
        }
        else
        {
            if (coincide(pointAt(x, 0), pointAt(x, 1)) || coincide(pointAt(x, 2), pointAt(x, 3)))
                return false;
            u = pointAt(x, 1) - pointAt(x, 0);
            v = pointAt(x, 3) - pointAt(x, 2);
        }
        return true;
    }
    int m_;
};

}  // namespace

Ptr<SegmentLength> SegmentLength::create() { return makePtr<SegmentLengthImpl>(); }
Ptr<TriangleArea> TriangleArea::create() { return makePtr<TriangleAreaImpl>(); }
Ptr<PointLineDistance> PointLineDistance::create() { return makePtr<PointLineDistanceImpl>(); }
Ptr<PointPlaneDistance> PointPlaneDistance::create() { return makePtr<PointPlaneDistanceImpl>(); }
Ptr<PolylineLength> PolylineLength::create() { return makePtr<PolylineLengthImpl>(); }

Ptr<AngleBetweenSegments> AngleBetweenSegments::create(int numPoints)
{
    if (numPoints != 3 && numPoints != 4)
        CV_Error(Error::StsOutOfRange,
                 format("numPoints must be 3 (an angle at a vertex) or 4 (two segments), got %d", numPoints));
    return makePtr<AngleBetweenSegmentsImpl>(numPoints);
}

Ptr<Measurement> createMeasurement(const String& kind, int numPoints)
{
    if (kind == "length") return SegmentLength::create();
    if (kind == "area") return TriangleArea::create();
    if (kind == "point-line") return PointLineDistance::create();
    if (kind == "point-plane") return PointPlaneDistance::create();
    if (kind == "angle") return AngleBetweenSegments::create(numPoints == 0 ? 3 : numPoints);
    if (kind == "polyline") return PolylineLength::create();
    CV_Error(Error::StsBadArg, format("kind must be one of length, area, point-line, point-plane, angle, polyline; "
                                      "got '%s'", kind.c_str()));
}

}  // namespace stereo_uncertainty
}  // namespace cv
