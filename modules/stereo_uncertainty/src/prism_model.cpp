// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The prism endoscope (ray-tracing, non-central) model's parameter bookkeeping: the geometry and its
// validation, the parameter vector k (getParams, withParams), the file format and create(). The ray tracing
// (back-projection, ray aiming, the forward map) is in prism_trace.cpp; see PrismModel in models.hpp.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "persistence.hpp"
#include "prism_model_impl.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {
namespace prism {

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

//! Plane j (0: entry, 1: exit) of a view in a Geometry (G: const or not).
template <class G>
static auto& planeNormal(G& g, int view, int j)
{
    return view == 0 ? (j == 0 ? g.view0Plane1Normal : g.view0Plane2Normal) : (j == 0 ? g.view1Plane1Normal : g.view1Plane2Normal);
}
template <class G>
static auto& planeOffset(G& g, int view, int j)
{
    return view == 0 ? (j == 0 ? g.view0Plane1Offset : g.view0Plane2Offset) : (j == 0 ? g.view1Plane1Offset : g.view1Plane2Offset);
}

static const char* const kPlaneFields[2][2][2] = { { { "view0Plane1Normal", "view0Plane1Offset" },
                                                     { "view0Plane2Normal", "view0Plane2Offset" } },
                                                   { { "view1Plane1Normal", "view1Plane1Offset" },
                                                     { "view1Plane2Normal", "view1Plane2Offset" } } };

//! makePlane() of plane j of a view of g, its fields named.
static Plane viewPlane(const PrismModel::Geometry& g, int view, int j)
{
    return makePlane(planeNormal(g, view, j), planeOffset(g, view, j), kPlaneFields[view][j][0], kPlaneFields[view][j][1]);
}

//! A view's validated planes into its channel and (as validated) into the geometry `stored`.
void PrismModelImpl::setChannel(int view, const Plane planes[2], Geometry& stored)
{
    for (int j = 0; j < 2; ++j)
    {
        const V3& n = planes[j].n;
        planeNormal(stored, view, j) = Vec3d(n.x(), n.y(), n.z());
        planeOffset(stored, view, j) = planes[j].d;
        ch_[view].plane[j] = planes[j];
    }
}

/** The ray of a view's centre pixel through its channel, which must reach the scene (throws naming the plane it
misses), and the side of the exit plane the rays leave to. */
void PrismModelImpl::traceCentre(int view)
{
    const double u0 = view == 0 ? 0.5 * (g_.uSplit - 0.5) : 0.5 * (g_.uSplit + g_.imageSize.width - 0.5);
    const double v0 = 0.5 * (g_.imageSize.height - 1);
    ch_[view].centrePixel = V2(u0, v0);
    V3 c, v;
    TraceFailure f;
    if (!trace<0>(view, u0, v0, false, c, v, 0, 0, &f))
        CV_Error(Error::StsBadArg,
                 format("PrismModel::Geometry::%s/%s: the plane is not in the field of view %d: the ray of its "
                        "central pixel (%g, %g) %s plane %d",
                        kPlaneFields[view][f.surface - 1][0], kPlaneFields[view][f.surface - 1][1], view, u0, v0,
                        f.status == STATUS_TOTAL_INTERNAL_REFLECTION ? "is totally internally reflected at"
                                                                     : "misses (is parallel to, or starts beyond)",
                        f.surface));
    const Plane& exitPlane = ch_[view].plane[1];
    ch_[view].sceneSide = exitPlane.n.dot(v) > 0 ? 1.0 : -1.0;
}

void PrismModelImpl::setGeometry(const Geometry& g, const PrismModelImpl* startsOf)
{
    haveAssigned_ = false;  // until assignParams() has set it: a throw below leaves a model only this repairs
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
    for (int view = 0; view < 2; ++view)
        for (int j = 0; j < 2; ++j)
            planes[view][j] = viewPlane(g, view, j);

    Geometry stored = g;
    for (int view = 0; view < 2; ++view)
        setChannel(view, planes[view], stored);

    // The rotation of this model's own geometry is kept when it does not change (assignParams()).
    const bool sameRotation = startsOf == this && g.lensFromWorldRotation == g_.lensFromWorldRotation;
    g_ = stored;
    setPose(g.lensFromWorldRotation, g.lensFromWorldTranslation, !sameRotation);
    for (int view = 0; view < 2; ++view)
    {
        traceCentre(view);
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

void PrismModelImpl::setPose(const Vec3d& rotation, const Vec3d& translation, bool rotationChanged)
{
    g_.lensFromWorldRotation = rotation;
    g_.lensFromWorldTranslation = translation;
    if (rotationChanged)
    {
        Matx33d R;
        Matx<double, 3, 9> dR;
        Rodrigues(rotation, R, dR);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
            {
                R_(r, c) = R(r, c);
                for (int j = 0; j < 3; ++j)
                    dR_[j](r, c) = dR(j, 3 * r + c);
            }
    }
    t_ = V3(translation[0], translation[1], translation[2]);
    identityE_ = rotation == Vec3d() && translation == Vec3d();
}

/** Whether a and b differ at most in the lensFromWorld pose and, if view is 0 or 1, in that view's planes (all else
bit for bit the same). */
static bool sameExcept(const PrismModel::Geometry& a, const PrismModel::Geometry& b, int view)
{
    if (!(a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy && a.skew == b.skew && a.k1 == b.k1 &&
          a.k2 == b.k2 && a.imageSize == b.imageSize && a.uSplit == b.uSplit && a.glassIndex == b.glassIndex))
        return false;
    for (int v = 0; v < 2; ++v)
        for (int j = 0; j < 2 && v != view; ++j)
            if (!(planeNormal(a, v, j) == planeNormal(b, v, j) && planeOffset(a, v, j) == planeOffset(b, v, j)))
                return false;
    return true;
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

bool PrismModelImpl::geometryFromParams(const double* p, Geometry& g, int& bad, const double* reuseK,
                                        const Geometry* reuseG) const
{
    for (int i = 0; i < NUM_PARAMS; ++i)
        if (!std::isfinite(p[i]))
        {
            bad = i;
            return false;
        }
    g = g_;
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
                {
                    bad = base + a;
                    return false;
                }
            if (reuseK && std::memcmp(p + base, reuseK + base, 3 * sizeof(double)) == 0)
                *normals[view][j] = planeNormal(*reuseG, view, j);  // the same angles, bit for bit: the same normal
            else
            {
                const V3 n = V3(std::tan(p[base]), std::tan(p[base + 1]), 1).normalized();
                *normals[view][j] = Vec3d(n.x(), n.y(), n.z());
            }
            *offsets[view][j] = p[base + 2];
        }
    for (int i = 0; i < 3; ++i)
    {
        g.lensFromWorldRotation[i] = p[K_ROT + i];
        g.lensFromWorldTranslation[i] = p[K_TRANS + i];
    }
    bad = !(g.fx > 0) ? K_FX : !(g.fy > 0) ? K_FY : !(g.glassIndex >= 1) ? K_NG : -1;
    return bad < 0;
}

Ptr<ImageFormationModel> PrismModelImpl::withParams(InputArray params) const
{
    const Mat k = detail::toColumnVector(params, "params");
    if (k.rows != NUM_PARAMS)
        CV_Error(Error::StsBadArg, format("params must have %d entries (PrismModel::paramNames()), got %d", NUM_PARAMS,
                                          k.rows));
    const double* p = k.ptr<double>();
    Geometry g;
    int bad;
    if (!geometryFromParams(p, g, bad))
    {
        const String name = paramNames()[bad];
        if (!std::isfinite(p[bad]))
            CV_Error(Error::StsBadArg, format("params[%d] (%s) must be finite, got %g", bad, name.c_str(), p[bad]));
        if (bad == K_FX || bad == K_FY)
            CV_Error(Error::StsBadArg, format("params[%d] (%s) must be positive, got %g", bad, name.c_str(), p[bad]));
        if (bad == K_NG)
            CV_Error(Error::StsBadArg, format("params[%d] (n_g) must be >= 1, got %g", K_NG, p[bad]));
        CV_Error(Error::StsBadArg, format("params[%d] (%s) must be a normal angle in (-pi/2, pi/2), got %g", bad,
                                          name.c_str(), p[bad]));
    }
    return makePtr<PrismModelImpl>(g, *this);
}

bool PrismModelImpl::assignParams(const double* k)
{
    Geometry g;
    int bad;
    // The planes whose angles did not change since the last assignment keep their normals (no tangents again).
    if (!geometryFromParams(k, g, bad, haveAssigned_ ? assignedK_ : 0, &assigned_))
        return false;
    if (haveAssigned_ && sameExcept(g, assigned_, -1))
    {
        // Only the lens pose moved since the last assignment (a drawn lensFromWorld): the channels (planes, traced
        // centre rays, starts) are in the lens frame and stay; setGeometry() would redo them, and validate, to
        // the same values.
        setPose(g.lensFromWorldRotation, g.lensFromWorldTranslation, g.lensFromWorldRotation != g_.lensFromWorldRotation);
    }
    else if (haveAssigned_ && (sameExcept(g, assigned_, 0) || sameExcept(g, assigned_, 1)))
    {
        // One view's planes moved (and perhaps the pose): the other channel depends on nothing that changed, so
        // only this one is validated, traced and derived again, as setGeometry() would (the same functions).
        const int view = sameExcept(g, assigned_, 0) ? 0 : 1;
        haveAssigned_ = false;  // until this has succeeded, as in setGeometry()
        try
        {
            const Plane planes[2] = {viewPlane(g, view, 0), viewPlane(g, view, 1)};
            Geometry stored = g_;
            setChannel(view, planes, stored);
            const bool rotationChanged = g.lensFromWorldRotation != g_.lensFromWorldRotation;
            g_ = stored;
            setPose(g.lensFromWorldRotation, g.lensFromWorldTranslation, rotationChanged);
            traceCentre(view);
        }
        catch (const cv::Exception&)
        {
            return false;  // withParams() throws the same
        }
    }
    else
    {
        try
        {
            setGeometry(g, this);  // keeps this model's ray-aiming starts, as withParams() keeps the source's
        }
        catch (const cv::Exception&)
        {
            return false;  // e.g. a plane out of the field of view: withParams() throws the same
        }
    }
    // The geometry as the parameters give it (g_ holds the planes as validated, which may differ from it in the
    // last bit), to compare the next assignment with, and the parameters themselves.
    assigned_ = g;
    std::copy(k, k + NUM_PARAMS, assignedK_);
    haveAssigned_ = true;
    return true;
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

}  // namespace prism
}  // namespace detail

Ptr<PrismModel> PrismModel::create(const PrismModel::Geometry& geometry)
{
    return makePtr<detail::prism::PrismModelImpl>(geometry);
}

}  // namespace stereo_uncertainty
}  // namespace cv
