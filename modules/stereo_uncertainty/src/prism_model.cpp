// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The prism endoscope (ray-tracing, non-central) model: closed-form back-projection with analytic
// Jacobians by forward-mode chain rule, and the forward map by ray aiming (Gauss-Newton on the pixel)
// with its Jacobians from the implicit function theorem. See PrismModel in models.hpp.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "persistence.hpp"

namespace cv {
namespace stereo_uncertainty {

namespace {

typedef Eigen::Vector3d V3;
typedef Eigen::Vector2d V2;
typedef Eigen::Matrix3d M3;

// ---- parameter vector k ------------------------------------------------------------------------------
enum
{
    K_FX = 0, K_FY, K_CX, K_CY, K_SKEW, K_K1, K_K2, K_NG,
    K_PLANE1 = 8,   // + 3 * view: angle_x, angle_y, d
    K_PLANE2 = 14,  // + 3 * view
    K_ROT = 20, K_TRANS = 23,
    NUM_PARAMS = 26
};

// Columns of the derivatives carried through the trace: the pixel, then the parameters one view depends on.
enum
{
    L_U = 0, L_V, L_FX, L_FY, L_CX, L_CY, L_SKEW, L_K1, L_K2, L_NG,
    L_A1, L_B1, L_D1, L_A2, L_B2, L_D2, L_RX, L_RY, L_RZ, L_TX, L_TY, L_TZ,
    L_PIXEL = 2,  // number of columns of a pixel-only trace
    L_ALL = 22    // number of columns of a full trace
};

// Column of k for each local parameter column (index >= L_FX) of a view.
static int paramIndexOf(int localCol, int view)
{
    if (localCol <= L_NG) return localCol - L_FX + K_FX;
    if (localCol <= L_D1) return K_PLANE1 + 3 * view + (localCol - L_A1);
    if (localCol <= L_D2) return K_PLANE2 + 3 * view + (localCol - L_A2);
    return K_ROT + (localCol - L_RX);
}

// Ray-plane intersection: the ray o + s d (s > 0) and the plane n.x = dd.
const double kParallelTol = 1e-12;

struct Plane
{
    V3 n;                          // unit normal, n_z > 0
    double d;                      // offset, mm
    Eigen::Matrix<double, 3, 2> dn;  // dn / d(angle_x, angle_y)
};

// A view's refracting planes and the ray-aiming start (its virtual pinhole).
struct Channel
{
    Plane plane[2];
    V3 centre;                      // least-squares virtual centre of the view's rays, lens frame, mm
    Eigen::Matrix<double, 10, 2> poly;  // cubic map (tan_x, tan_y) of a ray direction -> pixel
    double tanMin[2], tanMax[2];    // range of the fit's directions (the start is clamped to it)
    V2 centrePixel;                 // centre of the view's half of the image
    double sceneSide;               // sign of n.x - d of plane 2 on the side the rays leave to
};

// The monomials of the cubic start map.
static inline Eigen::Matrix<double, 10, 1> cubicTerms(double a, double b)
{
    Eigen::Matrix<double, 10, 1> m;
    m << 1, a, b, a * a, a * b, b * b, a * a * a, a * a * b, a * b * b, b * b * b;
    return m;
}

// Where the trace stopped when it failed.
struct TraceFailure
{
    int status;   // STATUS_MISSED_SURFACE or STATUS_TOTAL_INTERNAL_REFLECTION
    int surface;  // 1 or 2
};

class PrismModelImpl CV_FINAL : public PrismModel
{
public:
    explicit PrismModelImpl(const Geometry& g) { setGeometry(g); }
    /** A model of geometry g whose ray-aiming starts are taken from `startsOf` instead of being fitted again:
    withParams() for the small perturbations of Monte Carlo and the unscented transform, where fitting the
    start (a 41x41 trace and a least-squares fit per view) would cost a hundred times the projection. The
    start is only an initial guess: aim() converges from it (or retries from the centre pixel) to the same
    pixel, or reports failure. */
    PrismModelImpl(const Geometry& g, const PrismModelImpl& startsOf) { setGeometry(g, &startsOf); }

    // ---- ImageFormationModel ----
    int numViews() const CV_OVERRIDE { return 2; }
    Size imageSize(int view) const CV_OVERRIDE
    {
        checkView(view);
        return g_.imageSize;
    }
    bool isInImage(int view, const Point2d& p) const CV_OVERRIDE
    {
        checkView(view);
        return p.x >= -0.5 && p.x <= g_.imageSize.width - 0.5 && p.y >= -0.5 && p.y <= g_.imageSize.height - 0.5 &&
               inChannel(view, p.x);
    }
    bool hasExplicitForward() const CV_OVERRIDE { return false; }
    int numParams() const CV_OVERRIDE { return NUM_PARAMS; }
    std::vector<String> paramNames() const CV_OVERRIDE;
    void getParams(OutputArray params) const CV_OVERRIDE;
    Ptr<ImageFormationModel> withParams(InputArray params) const CV_OVERRIDE;
    int projectPoint(int view, const Vec3d& worldPoint, Vec2d& imagePoint, Matx23d* dPoint = 0,
                     double* dParams = 0) const CV_OVERRIDE;
    int backprojectPoint(int view, const Vec2d& imagePoint, Ray& ray, Matx<double, 6, 2>* dImage = 0,
                         double* dParams = 0) const CV_OVERRIDE;

    // ---- PrismModel ----
    Geometry getGeometry() const CV_OVERRIDE { return g_; }

    // ---- Algorithm ----
    void write(FileStorage& fs) const CV_OVERRIDE;
    void read(const FileNode& fn) CV_OVERRIDE;
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.PrismModel"; }

private:
    void setGeometry(const Geometry& g, const PrismModelImpl* startsOf = 0);
    void buildStart(int view);
    int aim(int view, const V3& x, V2& p, V3& c, V3& v) const;
    static void checkView(int view)
    {
        CV_CheckGE(view, 0, "view must be 0 or 1 (the prism model has two views)");
        CV_CheckLT(view, 2, "view must be 0 or 1 (the prism model has two views)");
    }
    bool inChannel(int view, double u) const { return view == 0 ? u < g_.uSplit : u >= g_.uSplit; }

    /* Traces pixel (u, v) of a view through the lens and the view's planes (no channel check). On success
    returns true with the ray (c, v) in the lens frame (world frame when `world`) and, when N > 0, its
    derivatives along the first N local columns (N = L_PIXEL: the pixel; N = L_ALL: pixel and parameters). */
    template <int N>
    bool trace(int view, double u, double v, bool world, V3& c, V3& dir, Eigen::Matrix<double, 3, N>* Dc,
               Eigen::Matrix<double, 3, N>* Dv, TraceFailure* failure) const;

    Geometry g_;
    Channel ch_[2];
    M3 R_;                 // lensFromWorld rotation
    V3 t_;                 // lensFromWorld translation, mm
    M3 dR_[3];             // dR / d rvec_j
    bool identityE_ = true;
};

// ---- geometry, validation and k -----------------------------------------------------------------------

static void checkFinite(double x, const char* field)
{
    if (!std::isfinite(x))
        CV_Error(Error::StsBadArg, format("PrismModel::Geometry::%s must be finite, got %g", field, x));
}

static void checkFinite(const Vec3d& x, const char* field)
{
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(x[i]))
            CV_Error(Error::StsBadArg, format("PrismModel::Geometry::%s must be finite, got (%g, %g, %g)", field,
                                              x[0], x[1], x[2]));
}

// Validates a plane, returns it with n_z > 0 and its normal-angle derivative.
static Plane makePlane(const Vec3d& normal, double offset, const char* normalField, const char* offsetField)
{
    checkFinite(normal, normalField);
    checkFinite(offset, offsetField);
    const double len = std::sqrt(normal.dot(normal));
    if (!(std::abs(len - 1) <= 1e-9))
        CV_Error(Error::StsBadArg,
                 format("PrismModel::Geometry::%s must be a unit normal (|n| = 1 to 1e-9), got (%g, %g, %g) of length %.12g",
                        normalField, normal[0], normal[1], normal[2], len));
    Plane p;
    p.n = V3(normal[0], normal[1], normal[2]);
    // Normalize, but leave a normal that is unit to rounding as it is, so that create(getGeometry()) and a
    // write/read round trip reproduce the model exactly.
    if (std::abs(len - 1) > 4 * std::numeric_limits<double>::epsilon())
        p.n /= len;
    p.d = offset;
    if (!(std::abs(p.n.z()) > 1e-9))
        CV_Error(Error::StsBadArg,
                 format("PrismModel::Geometry::%s = (%g, %g, %g) is perpendicular to the optical axis: the plane is "
                        "parallel to it and cannot cross the field",
                        normalField, normal[0], normal[1], normal[2]));
    if (p.n.z() < 0)
    {
        p.n = -p.n;
        p.d = -p.d;
    }
    // n = normalize(tan ax, tan ay, 1): m = n / n_z, |m| = 1 / n_z, dn/dm = (I - n n^T) / |m|.
    const M3 P = (M3::Identity() - p.n * p.n.transpose()) * p.n.z();
    const double tx = p.n.x() / p.n.z(), ty = p.n.y() / p.n.z();
    p.dn.col(0) = P.col(0) * (1 + tx * tx);
    p.dn.col(1) = P.col(1) * (1 + ty * ty);
    return p;
}

void PrismModelImpl::setGeometry(const Geometry& g, const PrismModelImpl* startsOf)
{
    checkFinite(g.fx, "fx");
    checkFinite(g.fy, "fy");
    checkFinite(g.cx, "cx");
    checkFinite(g.cy, "cy");
    checkFinite(g.skew, "skew");
    checkFinite(g.k1, "k1");
    checkFinite(g.k2, "k2");
    checkFinite(g.uSplit, "uSplit");
    checkFinite(g.glassIndex, "glassIndex");
    checkFinite(g.lensFromWorldRotation, "lensFromWorldRotation");
    checkFinite(g.lensFromWorldTranslation, "lensFromWorldTranslation");
    if (g.imageSize.width <= 0 || g.imageSize.height <= 0)
        CV_Error(Error::StsBadArg, format("PrismModel::Geometry::imageSize must be positive, got %dx%d",
                                          g.imageSize.width, g.imageSize.height));
    if (!(g.uSplit > 0 && g.uSplit < g.imageSize.width))
        CV_Error(Error::StsBadArg, format("PrismModel::Geometry::uSplit must lie inside the image (0 < uSplit < %d), "
                                          "got %g", g.imageSize.width, g.uSplit));
    if (!(g.fx > 0))
        CV_Error(Error::StsBadArg, format("PrismModel::Geometry::fx must be positive, got %g", g.fx));
    if (!(g.fy > 0))
        CV_Error(Error::StsBadArg, format("PrismModel::Geometry::fy must be positive, got %g", g.fy));
    if (!(g.glassIndex >= 1))
        CV_Error(Error::StsBadArg, format("PrismModel::Geometry::glassIndex must be >= 1 (air is 1), got %g",
                                          g.glassIndex));
    Plane planes[2][2];
    planes[0][0] = makePlane(g.view0Plane1Normal, g.view0Plane1Offset, "view0Plane1Normal", "view0Plane1Offset");
    planes[0][1] = makePlane(g.view0Plane2Normal, g.view0Plane2Offset, "view0Plane2Normal", "view0Plane2Offset");
    planes[1][0] = makePlane(g.view1Plane1Normal, g.view1Plane1Offset, "view1Plane1Normal", "view1Plane1Offset");
    planes[1][1] = makePlane(g.view1Plane2Normal, g.view1Plane2Offset, "view1Plane2Normal", "view1Plane2Offset");

    Matx33d R;
    Matx<double, 3, 9> dR;
    Rodrigues(g.lensFromWorldRotation, R, dR);

    Geometry stored = g;
    Vec3d* normals[2][2] = { { &stored.view0Plane1Normal, &stored.view0Plane2Normal },
                             { &stored.view1Plane1Normal, &stored.view1Plane2Normal } };
    double* offsets[2][2] = { { &stored.view0Plane1Offset, &stored.view0Plane2Offset },
                              { &stored.view1Plane1Offset, &stored.view1Plane2Offset } };
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
        {
            const V3& n = planes[i][j].n;
            *normals[i][j] = Vec3d(n.x(), n.y(), n.z());
            *offsets[i][j] = planes[i][j].d;
            ch_[i].plane[j] = planes[i][j];
        }

    g_ = stored;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
        {
            R_(r, c) = R(r, c);
            for (int j = 0; j < 3; ++j)
                dR_[j](r, c) = dR(j, 3 * r + c);
        }
    t_ = V3(g.lensFromWorldTranslation[0], g.lensFromWorldTranslation[1], g.lensFromWorldTranslation[2]);
    identityE_ = g.lensFromWorldRotation == Vec3d() && g.lensFromWorldTranslation == Vec3d();
    static const char* const planeFields[2][2] = { { "view0Plane1Normal/view0Plane1Offset",
                                                     "view0Plane2Normal/view0Plane2Offset" },
                                                   { "view1Plane1Normal/view1Plane1Offset",
                                                     "view1Plane2Normal/view1Plane2Offset" } };
    for (int view = 0; view < 2; ++view)
    {
        const double u0 = view == 0 ? 0.5 * (g.uSplit - 0.5) : 0.5 * (g.uSplit + g.imageSize.width - 0.5);
        const double v0 = 0.5 * (g.imageSize.height - 1);
        ch_[view].centrePixel = V2(u0, v0);
        V3 c, v;
        TraceFailure f;
        if (!trace<0>(view, u0, v0, false, c, v, 0, 0, &f))
            CV_Error(Error::StsBadArg,
                     format("PrismModel::Geometry::%s: the plane is not in the field of view %d: the ray of its "
                            "central pixel (%g, %g) %s plane %d",
                            planeFields[view][f.surface - 1], view, u0, v0,
                            f.status == STATUS_TOTAL_INTERNAL_REFLECTION ? "is totally internally reflected at"
                                                                         : "misses (is parallel to, or starts beyond)",
                            f.surface));
        const Plane& exitPlane = ch_[view].plane[1];
        ch_[view].sceneSide = exitPlane.n.dot(v) > 0 ? 1.0 : -1.0;
        if (startsOf)
        {
            const Channel& from = startsOf->ch_[view];
            ch_[view].centre = from.centre;
            ch_[view].poly = from.poly;
            for (int a = 0; a < 2; ++a)
            {
                ch_[view].tanMin[a] = from.tanMin[a];
                ch_[view].tanMax[a] = from.tanMax[a];
            }
        }
        else
            buildStart(view);
    }
}

// The ray-aiming start of a view: trace a grid of its pixels, take the least-squares centre of the rays
// and fit pixel = cubic(direction tangents) by linear least squares.
void PrismModelImpl::buildStart(int view)
{
    Channel& ch = ch_[view];
    const int G = 41;
    const double w = g_.imageSize.width, h = g_.imageSize.height;
    const double u0 = view == 0 ? -0.5 : g_.uSplit, u1 = view == 0 ? g_.uSplit : w - 0.5;
    std::vector<V3> cs, vs;
    std::vector<V2> ps;
    cs.reserve(G * G); vs.reserve(G * G); ps.reserve(G * G);
    for (int i = 0; i < G; ++i)
        for (int j = 0; j < G; ++j)
        {
            // Grid strictly inside the half (the split column itself belongs to view 1).
            const double u = u0 + (u1 - u0) * (i + 0.5) / G, v = -0.5 + h * (j + 0.5) / G;
            V3 c, d;
            if (trace<0>(view, u, v, false, c, d, 0, 0, 0) && d.z() > 1e-3)
            {
                cs.push_back(c);
                vs.push_back(d);
                ps.push_back(V2(u, v));
            }
        }
    const int n = (int)cs.size();
    M3 A = M3::Zero();
    V3 b = V3::Zero();
    for (int i = 0; i < n; ++i)
    {
        const M3 P = M3::Identity() - vs[i] * vs[i].transpose();
        A += P;
        b += P * cs[i];
    }
    ch.centre = n >= 2 ? V3(A.ldlt().solve(b)) : V3(0, 0, 0);
    // Fit on the directions from the centre to points far along the rays (the start for a point at a
    // typical working distance), so the start is good for a point anywhere along the ray.
    Eigen::MatrixXd M(n, 10), P(n, 2);
    ch.tanMin[0] = ch.tanMin[1] = 1e300;
    ch.tanMax[0] = ch.tanMax[1] = -1e300;
    for (int i = 0; i < n; ++i)
    {
        const double a = vs[i].x() / vs[i].z(), bb = vs[i].y() / vs[i].z();
        M.row(i) = cubicTerms(a, bb).transpose();
        P.row(i) = ps[i].transpose();
        ch.tanMin[0] = std::min(ch.tanMin[0], a);
        ch.tanMax[0] = std::max(ch.tanMax[0], a);
        ch.tanMin[1] = std::min(ch.tanMin[1], bb);
        ch.tanMax[1] = std::max(ch.tanMax[1], bb);
    }
    if (n >= 10)
        ch.poly = M.colPivHouseholderQr().solve(P);
    else
    {
        // Too few valid rays for a fit (a geometry with a tiny field): start at the centre pixel.
        ch.poly.setZero();
        ch.poly.row(0) = ch.centrePixel.transpose();
        ch.tanMin[0] = ch.tanMin[1] = -1;
        ch.tanMax[0] = ch.tanMax[1] = 1;
    }
}

std::vector<String> PrismModelImpl::paramNames() const
{
    std::vector<String> names = { "fx", "fy", "cx", "cy", "skew", "k1", "k2", "n_g" };
    for (int plane = 1; plane <= 2; ++plane)
        for (int view = 0; view < 2; ++view)
            for (const char* s : { "angle_x", "angle_y", "d" })
                names.push_back(format("plane%d.view%d.%s", plane, view, s));
    for (const char* s : { "rx", "ry", "rz", "tx", "ty", "tz" })
        names.push_back(String("lensFromWorld.") + s);
    return names;
}

void PrismModelImpl::getParams(OutputArray params) const
{
    params.create(NUM_PARAMS, 1, CV_64F);
    Mat k = params.getMat();
    double* p = k.ptr<double>();
    p[K_FX] = g_.fx; p[K_FY] = g_.fy; p[K_CX] = g_.cx; p[K_CY] = g_.cy; p[K_SKEW] = g_.skew;
    p[K_K1] = g_.k1; p[K_K2] = g_.k2; p[K_NG] = g_.glassIndex;
    for (int view = 0; view < 2; ++view)
        for (int j = 0; j < 2; ++j)
        {
            const Plane& pl = ch_[view].plane[j];
            double* q = p + (j == 0 ? K_PLANE1 : K_PLANE2) + 3 * view;
            q[0] = std::atan2(pl.n.x(), pl.n.z());
            q[1] = std::atan2(pl.n.y(), pl.n.z());
            q[2] = pl.d;
        }
    for (int i = 0; i < 3; ++i)
    {
        p[K_ROT + i] = g_.lensFromWorldRotation[i];
        p[K_TRANS + i] = g_.lensFromWorldTranslation[i];
    }
}

Ptr<ImageFormationModel> PrismModelImpl::withParams(InputArray params) const
{
    const Mat k = detail::toColumnVector(params, "params");
    if (k.rows != NUM_PARAMS)
        CV_Error(Error::StsBadArg, format("params must have %d entries (PrismModel::paramNames()), got %d", NUM_PARAMS,
                                          k.rows));
    const std::vector<String> names = paramNames();
    const double* p = k.ptr<double>();
    for (int i = 0; i < NUM_PARAMS; ++i)
        if (!std::isfinite(p[i]))
            CV_Error(Error::StsBadArg, format("params[%d] (%s) must be finite, got %g", i, names[i].c_str(), p[i]));
    Geometry g = g_;
    g.fx = p[K_FX]; g.fy = p[K_FY]; g.cx = p[K_CX]; g.cy = p[K_CY]; g.skew = p[K_SKEW];
    g.k1 = p[K_K1]; g.k2 = p[K_K2]; g.glassIndex = p[K_NG];
    Vec3d* normals[2][2] = { { &g.view0Plane1Normal, &g.view0Plane2Normal }, { &g.view1Plane1Normal, &g.view1Plane2Normal } };
    double* offsets[2][2] = { { &g.view0Plane1Offset, &g.view0Plane2Offset }, { &g.view1Plane1Offset, &g.view1Plane2Offset } };
    for (int view = 0; view < 2; ++view)
        for (int j = 0; j < 2; ++j)
        {
            const int base = (j == 0 ? K_PLANE1 : K_PLANE2) + 3 * view;
            for (int a = 0; a < 2; ++a)
                if (!(std::abs(p[base + a]) < 0.5 * CV_PI - 1e-9))
                    CV_Error(Error::StsBadArg, format("params[%d] (%s) must be a normal angle in (-pi/2, pi/2), got %g",
                                                      base + a, names[base + a].c_str(), p[base + a]));
            const V3 n = V3(std::tan(p[base]), std::tan(p[base + 1]), 1).normalized();
            *normals[view][j] = Vec3d(n.x(), n.y(), n.z());
            *offsets[view][j] = p[base + 2];
        }
    for (int i = 0; i < 3; ++i)
    {
        g.lensFromWorldRotation[i] = p[K_ROT + i];
        g.lensFromWorldTranslation[i] = p[K_TRANS + i];
    }
    if (!(g.fx > 0) || !(g.fy > 0))
        CV_Error(Error::StsBadArg, format("params[%d] (%s) must be positive, got %g", g.fx > 0 ? K_FY : K_FX,
                                          g.fx > 0 ? "fy" : "fx", g.fx > 0 ? g.fy : g.fx));
    if (!(g.glassIndex >= 1))
        CV_Error(Error::StsBadArg, format("params[%d] (n_g) must be >= 1, got %g", K_NG, g.glassIndex));
    return makePtr<PrismModelImpl>(g, *this);
}

// ---- the trace ----------------------------------------------------------------------------------------

template <int N>
bool PrismModelImpl::trace(int view, double u, double v, bool world, V3& c, V3& dir, Eigen::Matrix<double, 3, N>* Dc,
                           Eigen::Matrix<double, 3, N>* Dv, TraceFailure* failure) const
{
    typedef Eigen::Matrix<double, 3, N> D3;
    typedef Eigen::Matrix<double, 2, N> D2;
    constexpr bool withParams = N == L_ALL;
    const Channel& ch = ch_[view];
    const double eta[2] = { 1.0 / g_.glassIndex, g_.glassIndex };

    // 1. affine inverse
    const double yd = (v - g_.cy) / g_.fy;
    const double xd = (u - g_.cx - g_.skew * yd) / g_.fx;
    // 2. inverse radial distortion
    const double r2 = xd * xd + yd * yd;
    const double f = 1 + r2 * (g_.k1 + r2 * g_.k2);
    // 3. ray from the projection centre
    V3 o(0, 0, 0), d = V3(xd * f, yd * f, 1);
    const double wn = d.norm();
    d /= wn;

    D3 Do, Dd;
    if constexpr (N > 0)
    {
        D2 Dxy = D2::Zero();  // d(xd, yd)
        Dxy(0, L_U) = 1 / g_.fx;
        Dxy(0, L_V) = -g_.skew / (g_.fx * g_.fy);
        Dxy(1, L_V) = 1 / g_.fy;
        if constexpr (withParams)
        {
            Dxy(1, L_FY) = -yd / g_.fy;
            Dxy(1, L_CY) = -1 / g_.fy;
            Dxy(0, L_FX) = -xd / g_.fx;
            Dxy(0, L_CX) = -1 / g_.fx;
            Dxy(0, L_SKEW) = -yd / g_.fx;
            Dxy(0, L_FY) = g_.skew * yd / (g_.fx * g_.fy);
            Dxy(0, L_CY) = g_.skew / (g_.fx * g_.fy);
        }
        // d(xu, yu) = (f I + g (xd, yd)(xd, yd)^T) d(xd, yd) + (xd, yd) (r^2 dk1 + r^4 dk2)
        const double gg = 2 * (g_.k1 + 2 * g_.k2 * r2);
        Eigen::Matrix2d J;
        J << f + gg * xd * xd, gg * xd * yd, gg * xd * yd, f + gg * yd * yd;
        D3 Dw = D3::Zero();
        Dw.template topRows<2>() = J * Dxy;
        if constexpr (withParams)
        {
            Dw(0, L_K1) += xd * r2;
            Dw(1, L_K1) += yd * r2;
            Dw(0, L_K2) += xd * r2 * r2;
            Dw(1, L_K2) += yd * r2 * r2;
        }
        Dd = (M3::Identity() - d * d.transpose()) / wn * Dw;
        Do.setZero();
    }

    // 4.-5. the two planes
    for (int j = 0; j < 2; ++j)
    {
        const Plane& pl = ch.plane[j];
        const double nd = pl.n.dot(d);
        if (!(std::abs(nd) > kParallelTol))
        {
            if (failure) *failure = { STATUS_MISSED_SURFACE, j + 1 };
            return false;
        }
        const double s = (pl.d - pl.n.dot(o)) / nd;
        if (!(s > 0))
        {
            if (failure) *failure = { STATUS_MISSED_SURFACE, j + 1 };
            return false;
        }
        const V3 p = o + s * d;
        // vector Snell law, normal oriented against the ray
        const double sigma = nd < 0 ? 1.0 : -1.0;
        const V3 nn = sigma * pl.n;
        const double cosi = -nn.dot(d);  // > 0
        const double e = eta[j];
        const double k = 1 - e * e * (1 - cosi * cosi);
        if (!(k > 0))
        {
            if (failure) *failure = { STATUS_TOTAL_INTERNAL_REFLECTION, j + 1 };
            return false;
        }
        const double sk = std::sqrt(k);
        const double a = e * cosi - sk;
        const V3 t = e * d + a * nn;

        if constexpr (N > 0)
        {
            // intersection: dp = Q (do + s dd) + (-d p^T / nd) dn + d / nd dD, Q = I - d n^T / nd
            const M3 Q = M3::Identity() - d * pl.n.transpose() / nd;
            const D3 Dp = Q * (Do + s * Dd);
            // refraction: dt = (e I - a_c nn nn^T) dd + sigma (a I - a_c nn d^T) dn + (d + a_e nn) de
            const double ac = e - e * e * cosi / sk;
            const M3 Ti = e * M3::Identity() - ac * nn * nn.transpose();
            Dd = Ti * Dd;
            if constexpr (withParams)
            {
                D3 DpP = Dp;
                const M3 Pn = -d * p.transpose() / nd;
                const int ca = j == 0 ? L_A1 : L_A2;
                DpP.col(ca) += Pn * pl.dn.col(0);
                DpP.col(ca + 1) += Pn * pl.dn.col(1);
                DpP.col(ca + 2) += d / nd;
                const M3 Tn = sigma * (a * M3::Identity() - ac * nn * d.transpose());
                Dd.col(ca) += Tn * pl.dn.col(0);
                Dd.col(ca + 1) += Tn * pl.dn.col(1);
                const double ae = cosi + e * (1 - cosi * cosi) / sk;
                const double deta = j == 0 ? -1 / (g_.glassIndex * g_.glassIndex) : 1.0;
                Dd.col(L_NG) += (d + ae * nn) * deta;
                Do = DpP;
            }
            else
                Do = Dp;
        }
        o = p;
        d = t;
    }

    // 6. lens frame -> world frame
    if (world && !identityE_)
    {
        c = R_.transpose() * (o - t_);
        dir = R_.transpose() * d;
        if constexpr (N > 0)
        {
            *Dc = R_.transpose() * Do;
            *Dv = R_.transpose() * Dd;
            if constexpr (withParams)
            {
                for (int j = 0; j < 3; ++j)
                {
                    Dc->col(L_RX + j) += dR_[j].transpose() * (o - t_);
                    Dv->col(L_RX + j) += dR_[j].transpose() * d;
                }
                Dc->template rightCols<3>() -= R_.transpose();
            }
        }
    }
    else
    {
        c = o;
        dir = d;
        if constexpr (N > 0)
        {
            *Dc = Do;
            *Dv = Dd;
            if constexpr (withParams)
                if (world)  // identity E: dR_j are the generators, dc/dt = -I
                {
                    for (int j = 0; j < 3; ++j)
                    {
                        Dc->col(L_RX + j) += dR_[j].transpose() * o;
                        Dv->col(L_RX + j) += dR_[j].transpose() * d;
                    }
                    Dc->template rightCols<3>() -= M3::Identity();
                }
        }
    }
    return true;
}

int PrismModelImpl::backprojectPoint(int view, const Vec2d& imagePoint, Ray& ray, Matx<double, 6, 2>* dImage,
                                     double* dParams) const
{
    checkView(view);
    const double u = imagePoint[0], v = imagePoint[1];
    if (!std::isfinite(u) || !std::isfinite(v))
        return STATUS_INVALID_INPUT;
    if (!inChannel(view, u))
        return STATUS_WRONG_CHANNEL;
    V3 c, d;
    TraceFailure f;
    bool ok;
    Eigen::Matrix<double, 3, L_ALL> Dc, Dv;
    Eigen::Matrix<double, 3, L_PIXEL> Dc2, Dv2;
    if (dParams)
        ok = trace<L_ALL>(view, u, v, true, c, d, &Dc, &Dv, &f);
    else if (dImage)
        ok = trace<L_PIXEL>(view, u, v, true, c, d, &Dc2, &Dv2, &f);
    else
        ok = trace<0>(view, u, v, true, c, d, 0, 0, &f);
    if (!ok)
        return f.status;
    ray.c = Vec3d(c.x(), c.y(), c.z());
    ray.v = Vec3d(d.x(), d.y(), d.z());
    if (dImage)
        for (int r = 0; r < 3; ++r)
            for (int col = 0; col < 2; ++col)
            {
                (*dImage)(r, col) = dParams ? Dc(r, col) : Dc2(r, col);
                (*dImage)(r + 3, col) = dParams ? Dv(r, col) : Dv2(r, col);
            }
    if (dParams)
    {
        std::fill(dParams, dParams + 6 * NUM_PARAMS, 0.0);
        for (int col = L_FX; col < L_ALL; ++col)
        {
            const int k = paramIndexOf(col, view);
            for (int r = 0; r < 3; ++r)
            {
                dParams[r * NUM_PARAMS + k] = Dc(r, col);
                dParams[(r + 3) * NUM_PARAMS + k] = Dv(r, col);
            }
        }
    }
    return STATUS_OK;
}

// Two unit vectors perpendicular to the unit vector v (and to each other).
static inline Eigen::Matrix<double, 3, 2> perpendicularBasis(const V3& v)
{
    const V3 a = std::abs(v.x()) < std::abs(v.y()) ? V3(1, 0, 0) : V3(0, 1, 0);
    Eigen::Matrix<double, 3, 2> B;
    B.col(0) = (a - v.dot(a) * v).normalized();
    B.col(1) = v.cross(B.col(0));
    return B;
}

// Ray aiming from the pixel p (the start): Gauss-Newton with step halving on b(p) = 0. On STATUS_OK, p is
// the pixel whose lens-frame ray (c, v) passes through x to 1e-9 mm.
int PrismModelImpl::aim(int view, const V3& x, V2& p, V3& c, V3& v) const
{
    typedef Eigen::Matrix<double, 3, L_PIXEL> D;
    D Dc, Dv;
    TraceFailure f;
    if (!trace<L_PIXEL>(view, p.x(), p.y(), false, c, v, &Dc, &Dv, &f))
        return f.status;

    const int maxIterations = 50, maxHalvings = 40;
    const double stepTol = 1e-10;      // px: stop when the Newton step is below this
    const double residualTol = 1e-9;   // mm: accept the converged pixel only if |b| is below this
    bool converged = false;
    int failStatus = STATUS_NO_CONVERGENCE;
    Eigen::Matrix<double, 3, 2> B = perpendicularBasis(v);
    V2 r = B.transpose() * (c - x);
    double rn = r.norm();
    for (int it = 0; it < maxIterations && !converged; ++it)
    {
        const double s = v.dot(x - c);
        const Eigen::Matrix2d J = B.transpose() * (Dc + s * Dv);
        const double det = J.determinant();
        if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
            break;
        const V2 step = -J.inverse() * r;
        if (!step.allFinite())
            break;
        if (step.norm() < stepTol)
        {
            converged = rn < residualTol;
            p += step;
            break;
        }
        double lambda = 1;
        bool accepted = false;
        int lastFailure = STATUS_NO_CONVERGENCE;
        for (int h = 0; h < maxHalvings; ++h, lambda *= 0.5)
        {
            const V2 pt = p + lambda * step;
            V3 ct, vt;
            D Dct, Dvt;
            if (!trace<L_PIXEL>(view, pt.x(), pt.y(), false, ct, vt, &Dct, &Dvt, &f))
            {
                lastFailure = f.status;
                continue;
            }
            const Eigen::Matrix<double, 3, 2> Bt = perpendicularBasis(vt);
            const V2 rt = Bt.transpose() * (ct - x);
            const double rtn = rt.norm();
            if (rtn < rn || lambda * step.norm() < stepTol)
            {
                p = pt; c = ct; v = vt; Dc = Dct; Dv = Dvt; B = Bt; r = rt; rn = rtn;
                accepted = true;
                if (lambda * step.norm() < stepTol)
                    converged = rn < residualTol;
                break;
            }
            lastFailure = STATUS_NO_CONVERGENCE;
        }
        if (!accepted)
        {
            failStatus = lastFailure;
            break;
        }
        // Creeping along the edge of the totally reflected region (or of the region whose rays miss a
        // plane): the point could be seen only through it.
        if (lambda < 1e-6 && (lastFailure == STATUS_TOTAL_INTERNAL_REFLECTION || lastFailure == STATUS_MISSED_SURFACE))
        {
            failStatus = lastFailure;
            break;
        }
        if (rn == 0)
            converged = true;
    }
    if (!converged)
        return failStatus;
    return STATUS_OK;
}

int PrismModelImpl::projectPoint(int view, const Vec3d& worldPoint, Vec2d& imagePoint, Matx23d* dPoint,
                                 double* dParams) const
{
    checkView(view);
    const V3 X(worldPoint[0], worldPoint[1], worldPoint[2]);
    if (!X.allFinite())
        return STATUS_INVALID_INPUT;
    const V3 x = identityE_ ? X : V3(R_ * X + t_);  // lens frame
    const Channel& ch = ch_[view];

    // Every ray of the view leaves plane 2 into the half-space on its scene side: a point elsewhere
    // (behind the lens, between the lens and the prism, inside the prism) is behind the view.
    const Plane& exitPlane = ch.plane[1];
    if (!(ch.sceneSide * (exitPlane.n.dot(x) - exitPlane.d) > 0))
        return STATUS_BEHIND_VIEW;
    // Start: the virtual pinhole of the view.
    const V3 rel = x - ch.centre;
    if (!(rel.z() > 1e-9 * rel.norm()))
        return STATUS_BEHIND_VIEW;
    const double ta = std::min(std::max(rel.x() / rel.z(), ch.tanMin[0]), ch.tanMax[0]);
    const double tb = std::min(std::max(rel.y() / rel.z(), ch.tanMin[1]), ch.tanMax[1]);
    V2 p = ch.poly.transpose() * cubicTerms(ta, tb);

    V3 c, v;
    const V2 start = p;
    int status = aim(view, x, p, c, v);
    if (status != STATUS_OK && (start - ch.centrePixel).norm() > 1)
    {
        // A start without a ray (e.g. in the totally reflected corners) or a poor one (a point near the edge
        // of the field): try again from the view's centre pixel, and report that attempt's outcome.
        p = ch.centrePixel;
        status = aim(view, x, p, c, v);
    }
    if (status != STATUS_OK)
        return status;
    if (!(v.dot(x - c) > 0))
        return STATUS_BEHIND_VIEW;
    if (!inChannel(view, p.x()))
    {
        // A pixel on the split itself comes back within the iteration's precision of it, on either side:
        // within splitTol it belongs to the view (and is moved onto the view's side).
        const double splitTol = 1e-9;  // px, the ray-aiming precision with a margin
        if (std::abs(p.x() - g_.uSplit) > splitTol)
            return STATUS_WRONG_CHANNEL;
        p.x() = view == 0 ? std::nextafter(g_.uSplit, -HUGE_VAL) : g_.uSplit;
    }
    imagePoint = Vec2d(p.x(), p.y());

    if (dPoint || dParams)
    {
        // Implicit function theorem on B^T (I - v v^T)(c - X) = 0 in the world frame.
        V3 cw, vw;
        Eigen::Matrix<double, 3, L_ALL> Dcw, Dvw;
        Eigen::Matrix<double, 3, L_PIXEL> Dcp, Dvp;
        bool ok;
        if (dParams)
            ok = trace<L_ALL>(view, p.x(), p.y(), true, cw, vw, &Dcw, &Dvw, 0);
        else
            ok = trace<L_PIXEL>(view, p.x(), p.y(), true, cw, vw, &Dcp, &Dvp, 0);
        if (!ok)
            return STATUS_NO_CONVERGENCE;  // cannot happen: the same pixel traced above
        const double s = vw.dot(X - cw);
        const Eigen::Matrix<double, 3, 2> Bw = perpendicularBasis(vw);
        Eigen::Matrix2d J;
        if (dParams)
            J = Bw.transpose() * (Dcw.leftCols<2>() + s * Dvw.leftCols<2>());
        else
            J = Bw.transpose() * (Dcp + s * Dvp);
        const Eigen::Matrix2d Ji = J.inverse();
        if (dPoint)
        {
            const Eigen::Matrix<double, 2, 3> G = Ji * Bw.transpose();
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 3; ++b)
                    (*dPoint)(a, b) = G(a, b);
        }
        if (dParams)
        {
            const Eigen::Matrix<double, 2, L_ALL> G =
                -Ji * Bw.transpose() * (Dcw + s * Dvw);
            std::fill(dParams, dParams + 2 * NUM_PARAMS, 0.0);
            for (int col = L_FX; col < L_ALL; ++col)
            {
                const int k = paramIndexOf(col, view);
                dParams[k] = G(0, col);
                dParams[NUM_PARAMS + k] = G(1, col);
            }
        }
    }
    return STATUS_OK;
}

// ---- file format --------------------------------------------------------------------------------------

static void writeVec(FileStorage& fs, const char* name, const Vec3d& v)
{
    fs << name << "[:" << v[0] << v[1] << v[2] << "]";
}

void PrismModelImpl::write(FileStorage& fs) const
{
    fs << "model" << "prism";
    fs << "image_width" << g_.imageSize.width << "image_height" << g_.imageSize.height;
    fs << "u_split" << g_.uSplit;
    fs << "camera" << "{"
       << "fx" << g_.fx << "fy" << g_.fy << "cx" << g_.cx << "cy" << g_.cy << "skew" << g_.skew
       << "k1" << g_.k1 << "k2" << g_.k2 << "}";
    fs << "glass_index" << g_.glassIndex;
    const Vec3d normals[2][2] = { { g_.view0Plane1Normal, g_.view0Plane2Normal },
                                  { g_.view1Plane1Normal, g_.view1Plane2Normal } };
    const double offsets[2][2] = { { g_.view0Plane1Offset, g_.view0Plane2Offset },
                                   { g_.view1Plane1Offset, g_.view1Plane2Offset } };
    for (int view = 0; view < 2; ++view)
    {
        fs << format("view%d", view) << "{";
        for (int j = 0; j < 2; ++j)
        {
            fs << format("plane%d", j + 1) << "{";
            writeVec(fs, "normal", normals[view][j]);
            fs << "d" << offsets[view][j] << "}";
        }
        fs << "}";
    }
    fs << "lens_from_world" << "{";
    writeVec(fs, "rvec", g_.lensFromWorldRotation);
    writeVec(fs, "tvec", g_.lensFromWorldTranslation);
    fs << "}";
}

// The readers and error style of persistence.hpp; the file name is prefixed by readCalibration().
static double readNumber(const FileNode& parent, const char* key, const String& prefix, bool required, double dflt)
{
    const String name = prefix.empty() ? String(key) : prefix + "." + key;
    const FileNode n = parent[key];
    if (detail::isMissing(n))
    {
        if (required)
            detail::missingNode(String(), name, "a number");
        return dflt;
    }
    return detail::readNumber(String(), n, name);
}

static Vec3d readVec3(const FileNode& parent, const char* key, const String& prefix)
{
    const String name = prefix + "." + key, expected = "a sequence of 3 numbers";
    const Mat v = detail::readVector(String(), detail::requireNode(String(), parent, key, name, expected), name, {3},
                                     expected);
    return Vec3d(v.at<double>(0), v.at<double>(1), v.at<double>(2));
}

void PrismModelImpl::read(const FileNode& fn)
{
    if (!fn.isMap())
        detail::fileError(Error::StsParseError, String(), "a prism model must be a map holding 'model: \"prism\"', got " +
                                                          detail::describeNode(fn));
    const char* const type = "the string \"prism\"";
    const FileNode m = detail::requireNode(String(), fn, "model", "model", type);
    if (!m.isString() || (String)m != "prism")
        detail::wrongNode(String(), m, "model", type);
    Geometry g;
    g.imageSize = Size(detail::readInt(String(), detail::requireNode(String(), fn, "image_width", "image_width", "an integer"),
                                       "image_width"),
                       detail::readInt(String(), detail::requireNode(String(), fn, "image_height", "image_height", "an integer"),
                                       "image_height"));
    g.uSplit = readNumber(fn, "u_split", "", true, 0);
    const FileNode cam = detail::requireNode(String(), fn, "camera", "camera", "a map (fx, fy, cx, cy, skew, k1, k2)");
    detail::checkMap(String(), cam, "camera", "a map (fx, fy, cx, cy, skew, k1, k2)");
    g.fx = readNumber(cam, "fx", "camera", true, 0);
    g.fy = readNumber(cam, "fy", "camera", true, 0);
    g.cx = readNumber(cam, "cx", "camera", true, 0);
    g.cy = readNumber(cam, "cy", "camera", true, 0);
    g.skew = readNumber(cam, "skew", "camera", false, 0);
    g.k1 = readNumber(cam, "k1", "camera", false, 0);
    g.k2 = readNumber(cam, "k2", "camera", false, 0);
    g.glassIndex = readNumber(fn, "glass_index", "", true, 0);
    Vec3d* normals[2][2] = { { &g.view0Plane1Normal, &g.view0Plane2Normal }, { &g.view1Plane1Normal, &g.view1Plane2Normal } };
    double* offsets[2][2] = { { &g.view0Plane1Offset, &g.view0Plane2Offset }, { &g.view1Plane1Offset, &g.view1Plane2Offset } };
    for (int view = 0; view < 2; ++view)
    {
        const String vname = format("view%d", view);
        const FileNode vn = detail::requireNode(String(), fn, vname.c_str(), vname, "a map (plane1, plane2)");
        for (int j = 0; j < 2; ++j)
        {
            const String pname = format("plane%d", j + 1), path = vname + "." + pname;
            const FileNode pn = detail::requireNode(String(), vn, pname.c_str(), path, "a map (normal, d)");
            detail::checkMap(String(), pn, path, "a map (normal, d)");
            *normals[view][j] = readVec3(pn, "normal", path);
            *offsets[view][j] = readNumber(pn, "d", path, true, 0);
        }
    }
    const FileNode e = fn["lens_from_world"];
    if (!detail::isMissing(e))
    {
        detail::checkMap(String(), e, "lens_from_world", "a map (rvec, tvec)");
        g.lensFromWorldRotation = readVec3(e, "rvec", "lens_from_world");
        g.lensFromWorldTranslation = readVec3(e, "tvec", "lens_from_world");
    }
    else
    {
        g.lensFromWorldRotation = Vec3d();
        g.lensFromWorldTranslation = Vec3d();
    }
    // Validate on a new model first, so that *this is unchanged when the file is invalid.
    Ptr<PrismModelImpl> tmp;
    try
    {
        tmp = makePtr<PrismModelImpl>(g);
    }
    catch (const cv::Exception& ex)
    {
        CV_Error(Error::StsParseError, "the prism model of the file is invalid: " + ex.err);
    }
    g_ = tmp->g_;
    ch_[0] = tmp->ch_[0];
    ch_[1] = tmp->ch_[1];
    R_ = tmp->R_;
    t_ = tmp->t_;
    for (int j = 0; j < 3; ++j)
        dR_[j] = tmp->dR_[j];
    identityE_ = tmp->identityE_;
}

}  // namespace

Ptr<PrismModel> PrismModel::create(const PrismModel::Geometry& geometry)
{
    return makePtr<PrismModelImpl>(geometry);
}

}  // namespace stereo_uncertainty
}  // namespace cv
