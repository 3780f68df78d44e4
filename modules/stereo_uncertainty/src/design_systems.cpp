// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The parametric systems of the design mode: design variables -> PinholeRigModel / PrismModel.
#include "precomp.hpp"
#include "opencv2/stereo_uncertainty/design.hpp"
#include "array_utils.hpp"

namespace cv {
namespace stereo_uncertainty {

int SystemDesign::variableIndex(const String& name) const
{
    const std::vector<String> names = variableNames();
    for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == name)
            return (int)i;
    String list;
    for (size_t i = 0; i < names.size(); ++i)
        list += (i ? ", " : "") + names[i];
    CV_Error(Error::StsBadArg, "'" + name + "' is not a variable of this design; its variables are " + list);
}

namespace {

//! One design variable: its name, unit, and domain.
struct VariableSpec
{
    const char* name;
    const char* unit;
    enum Domain { POSITIVE, ANY, ANGLE, HALF_OPEN_ANGLE, INDEX, PIXELS } domain;
};

/** Checks one value against its variable's domain; throws StsBadArg naming `owner` and the variable. */
void checkVariable(const char* owner, const VariableSpec& spec, double v)
{
    const char* why = 0;
    if (!std::isfinite(v))
        why = "must be finite";
    else
        switch (spec.domain)
        {
        case VariableSpec::POSITIVE: why = v > 0 ? why : "must be positive"; break;
        case VariableSpec::ANY: break;
        case VariableSpec::ANGLE: why = std::abs(v) < CV_PI / 2 ? why : "must be in (-pi/2, pi/2)"; break;
        case VariableSpec::HALF_OPEN_ANGLE: why = v > 0 && v < CV_PI / 2 ? why : "must be in (0, pi/2)"; break;
        case VariableSpec::INDEX: why = v >= 1 ? why : "must be at least 1 (air)"; break;
        case VariableSpec::PIXELS:
            if (!(v >= 1 && v <= 1e6 && v == std::floor(v))) why = "must be a whole number of pixels in [1, 10^6]";
            break;
        }
    if (why)
        CV_Error(Error::StsBadArg, format("%s: %s %s (%s), got %g", owner, spec.name, why, spec.unit, v));
}

/** The variable vector of a design from an InputArray, checked; throws naming the variable. */
template <size_t n>
std::vector<double> checkedVariables(const char* owner, const VariableSpec (&specs)[n], InputArray values)
{
    const Mat v = detail::toColumnVector(values, "values");
    if (v.rows != (int)n)
        CV_Error(Error::StsBadArg, format("%s: values must have %d entries (one per variable), got %d", owner, (int)n, v.rows));
    std::vector<double> out(n);
    for (size_t i = 0; i < n; ++i)
    {
        out[i] = v.at<double>((int)i);
        checkVariable(owner, specs[i], out[i]);
    }
    return out;
}

//! One field (VariableSpec::name, ::unit) of every variable of a design's table.
template <size_t n>
std::vector<String> specField(const VariableSpec (&specs)[n], const char* VariableSpec::*field)
{
    std::vector<String> s;
    for (const VariableSpec& v : specs)
        s.push_back(v.*field);
    return s;
}

/** What every parametric design shares: its variables (names, units, which are continuous, the values, a copy
with other values), from the design's VariableSpec table and its Params <-> vector conversion. */
template <class Interface, size_t n>
class ParametricDesign : public Interface
{
public:
    std::vector<String> variableNames() const CV_OVERRIDE { return specField(specs_, &VariableSpec::name); }
    std::vector<String> variableUnits() const CV_OVERRIDE { return specField(specs_, &VariableSpec::unit); }
    //! Whole pixels may be set, not varied.
    bool isContinuous(int index) const CV_OVERRIDE
    {
        CV_Assert(0 <= index && index < (int)n);
        return specs_[index].domain != VariableSpec::PIXELS;
    }
    void getVariables(OutputArray values) const CV_OVERRIDE { Mat(toVector(), true).copyTo(values); }
    Ptr<SystemDesign> withVariables(InputArray values) const CV_OVERRIDE
    {
        return withVector(checkedVariables(owner_, specs_, values));
    }

protected:
    ParametricDesign(const char* owner, const VariableSpec (&specs)[n]) : owner_(owner), specs_(specs) {}
    //! Checks the design's own variables (throws naming the variable).
    void checkOwnVariables() const { checkedVariables(owner_, specs_, toVector()); }
    //! The variables of this design, in specs_ order.
    virtual std::vector<double> toVector() const = 0;
    //! This design with the (checked) variables v.
    virtual Ptr<SystemDesign> withVector(const std::vector<double>& v) const = 0;

    const char* owner_;
    const VariableSpec (&specs_)[n];
};

void checkLimit(const char* owner, const char* field, double v)
{
    if (!(std::isfinite(v) && v >= 0))
        CV_Error(Error::StsBadArg, format("%s: params.%s must be finite and >= 0 (mm; 0 = no limit), got %g", owner, field, v));
}

// ---- the rig ------------------------------------------------------------------------------------------

const VariableSpec kRigVariables[] = {
    {"baseline", "mm", VariableSpec::POSITIVE},      {"toe_in", "rad", VariableSpec::ANGLE},
    {"focal_length", "mm", VariableSpec::POSITIVE},  {"pixel_pitch", "mm", VariableSpec::POSITIVE},
    {"image_width", "px", VariableSpec::PIXELS},     {"image_height", "px", VariableSpec::PIXELS},
    {"k1", "1", VariableSpec::ANY},                  {"k2", "1", VariableSpec::ANY},
    {"k3", "1", VariableSpec::ANY}};
class RigDesignImpl CV_FINAL : public ParametricDesign<RigDesign, sizeof(kRigVariables) / sizeof(kRigVariables[0])>
{
public:
    explicit RigDesignImpl(const Params& p) : ParametricDesign("RigDesign", kRigVariables), p_(p)
    {
        checkOwnVariables();
        checkLimit("RigDesign", "housingWidth", p.housingWidth);
        checkLimit("RigDesign", "maxWidth", p.maxWidth);
    }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.RigDesign"; }
    std::vector<double> toVector() const CV_OVERRIDE
    {
        return {p_.baseline, p_.toeIn, p_.focalLength, p_.pixelPitch, (double)p_.imageSize.width,
                (double)p_.imageSize.height, p_.k1, p_.k2, p_.k3};
    }
    Ptr<SystemDesign> withVector(const std::vector<double>& v) const CV_OVERRIDE
    {
        Params p = p_;
        p.baseline = v[0];
        p.toeIn = v[1];
        p.focalLength = v[2];
        p.pixelPitch = v[3];
        p.imageSize = Size((int)v[4], (int)v[5]);
        p.k1 = v[6];
        p.k2 = v[7];
        p.k3 = v[8];
        return makePtr<RigDesignImpl>(p);
    }
    Ptr<ImageFormationModel> createModel() const CV_OVERRIDE
    {
        const double f = p_.focalLength / p_.pixelPitch;
        const Matx33d A(f, 0, p_.imageSize.width / 2.0, 0, f, p_.imageSize.height / 2.0, 0, 0, 1);
        const Matx<double, 1, 5> D(p_.k1, p_.k2, 0, 0, p_.k3);
        const double a = p_.toeIn;
        const Matx33d R(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
        const Vec3d T = -(R * Vec3d(p_.baseline, 0, 0));  // camera 2 centred at (baseline, 0, 0) in camera 1's frame
        return PinholeRigModel::create(A, D, A, D, p_.imageSize, R, T);
    }
    String envelopeName() const CV_OVERRIDE { return "rig_width"; }
    double maxEnvelope() const CV_OVERRIDE { return p_.maxWidth; }
    double envelopeSize(const Ptr<ImageFormationModel>&, InputArray worldPoints) const CV_OVERRIDE
    {
        detail::checkFinite(detail::toPointMatrix(worldPoints, 3, "worldPoints"), "worldPoints");
        return p_.baseline + p_.housingWidth;
    }
    Params getParams() const CV_OVERRIDE { return p_; }

private:
    Params p_;
};

// ---- the endoscope ------------------------------------------------------------------------------------

const VariableSpec kEndoscopeVariables[] = {
    {"prism_angle", "rad", VariableSpec::HALF_OPEN_ANGLE}, {"glass_index", "1", VariableSpec::INDEX},
    {"plane1_z", "mm", VariableSpec::POSITIVE},            {"ridge_z", "mm", VariableSpec::POSITIVE},
    {"focal_length", "mm", VariableSpec::POSITIVE},        {"pixel_pitch", "mm", VariableSpec::POSITIVE},
    {"image_width", "px", VariableSpec::PIXELS},           {"image_height", "px", VariableSpec::PIXELS},
    {"k1", "1", VariableSpec::ANY},                        {"k2", "1", VariableSpec::ANY}};
class EndoscopeDesignImpl CV_FINAL
    : public ParametricDesign<EndoscopeDesign, sizeof(kEndoscopeVariables) / sizeof(kEndoscopeVariables[0])>
{
public:
    explicit EndoscopeDesignImpl(const Params& p) : ParametricDesign("EndoscopeDesign", kEndoscopeVariables), p_(p)
    {
        checkOwnVariables();
        checkLimit("EndoscopeDesign", "maxDiameter", p.maxDiameter);
    }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.EndoscopeDesign"; }
    std::vector<double> toVector() const CV_OVERRIDE
    {
        return {p_.prismAngle, p_.glassIndex, p_.plane1Z, p_.ridgeZ, p_.focalLength, p_.pixelPitch,
                (double)p_.imageSize.width, (double)p_.imageSize.height, p_.k1, p_.k2};
    }
    Ptr<SystemDesign> withVector(const std::vector<double>& v) const CV_OVERRIDE
    {
        Params p = p_;
        p.prismAngle = v[0];
        p.glassIndex = v[1];
        p.plane1Z = v[2];
        p.ridgeZ = v[3];
        p.focalLength = v[4];
        p.pixelPitch = v[5];
        p.imageSize = Size((int)v[6], (int)v[7]);
        p.k1 = v[8];
        p.k2 = v[9];
        return makePtr<EndoscopeDesignImpl>(p);
    }
    Ptr<ImageFormationModel> createModel() const CV_OVERRIDE
    {
        if (!(p_.ridgeZ > p_.plane1Z))
            CV_Error(Error::StsBadArg, format("EndoscopeDesign: ridge_z (%g mm) must be greater than plane1_z (%g mm): "
                                              "the front faces must lie in front of the back face", p_.ridgeZ, p_.plane1Z));
        PrismModel::Geometry g;
        g.imageSize = p_.imageSize;
        g.fx = g.fy = p_.focalLength / p_.pixelPitch;
        g.cx = p_.imageSize.width / 2.0;
        g.cy = p_.imageSize.height / 2.0;
        g.skew = 0;
        g.k1 = p_.k1;
        g.k2 = p_.k2;
        g.uSplit = p_.imageSize.width / 2.0;
        g.glassIndex = p_.glassIndex;
        g.view0Plane1Normal = g.view1Plane1Normal = Vec3d(0, 0, 1);
        g.view0Plane1Offset = g.view1Plane1Offset = p_.plane1Z;
        const double a = p_.prismAngle;
        g.view0Plane2Normal = Vec3d(-std::sin(a), 0, std::cos(a));
        g.view1Plane2Normal = Vec3d(std::sin(a), 0, std::cos(a));
        g.view0Plane2Offset = g.view1Plane2Offset = p_.ridgeZ * std::cos(a);  // the planes through (0, 0, ridge_z)
        g.lensFromWorldRotation = g.lensFromWorldTranslation = Vec3d(0, 0, 0);
        return PrismModel::create(g);
    }
    String envelopeName() const CV_OVERRIDE { return "probe_diameter"; }
    double maxEnvelope() const CV_OVERRIDE { return p_.maxDiameter; }
    double envelopeSize(const Ptr<ImageFormationModel>& model, InputArray worldPoints) const CV_OVERRIDE
    {
        CV_Assert(model);
        const Mat X = detail::toPointMatrix(worldPoints, 3, "worldPoints");
        detail::checkFinite(X, "worldPoints");
        double r = 0;
        for (int j = 0; j < X.rows; ++j)
            for (int view = 0; view < model->numViews(); ++view)
            {
                Vec2d q;
                Ray ray;
                const Vec3d x(X.at<double>(j, 0), X.at<double>(j, 1), X.at<double>(j, 2));
                if (model->projectPoint(view, x, q) == STATUS_OK && model->backprojectPoint(view, q, ray) == STATUS_OK)
                    r = std::max(r, std::hypot(ray.c[0], ray.c[1]));  // the lens frame is the world frame
            }
        return 2 * r;
    }
    Params getParams() const CV_OVERRIDE { return p_; }

private:
    Params p_;
};

}  // namespace

RigDesign::Params::Params()
    : baseline(200), toeIn(0.1), focalLength(25), pixelPitch(0.006), imageSize(1600, 1200), k1(0.1), k2(0), k3(0),
      housingWidth(0), maxWidth(0)
{
}

Ptr<RigDesign> RigDesign::create(const RigDesign::Params& params) { return makePtr<RigDesignImpl>(params); }

EndoscopeDesign::Params::Params()
    : prismAngle(38 * CV_PI / 180), glassIndex(1.5168), plane1Z(0.8), ridgeZ(2.3), focalLength(1.274),
      pixelPitch(0.0014), imageSize(1920, 1080), k1(0.05), k2(0), maxDiameter(0)
{
}

Ptr<EndoscopeDesign> EndoscopeDesign::create(const EndoscopeDesign::Params& params)
{
    return makePtr<EndoscopeDesignImpl>(params);
}

}  // namespace stereo_uncertainty
}  // namespace cv
