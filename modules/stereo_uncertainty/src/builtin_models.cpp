// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The built-in models, in one place: the two systems of section 3 of Gorevoy et al. 2018 as this module
// reproduces them (the paper's two-camera rig, and the canonical prism endoscope of the project's
// specification, which is also PrismModel::Geometry()'s default), and the names builtinModel() and
// readCalibration() accept.
#include "precomp.hpp"

namespace cv {
namespace stereo_uncertainty {

// The canonical prism endoscope (doc/prism_model.markdown): a 1920x1080 sensor split at u = 960, f = 910 px,
// k1 = 0.05, glass n_g = 1.5168; plane 1 of both views is z = 0.8 mm, plane 2 passes through the ridge point
// (0, 0, 2.3) mm with n = normalize(-+tan 38 deg, 0, 1) for view 0 / view 1; lens frame = world frame.
PrismModel::Geometry::Geometry()
    : imageSize(1920, 1080), fx(910), fy(910), cx(960), cy(540), skew(0), k1(0.05), k2(0), uSplit(960),
      glassIndex(1.5168), view0Plane1Normal(0, 0, 1), view0Plane1Offset(0.8),
      view0Plane2Normal(-std::sin(38 * CV_PI / 180), 0, std::cos(38 * CV_PI / 180)),
      view0Plane2Offset(2.3 * std::cos(38 * CV_PI / 180)), view1Plane1Normal(0, 0, 1), view1Plane1Offset(0.8),
      view1Plane2Normal(std::sin(38 * CV_PI / 180), 0, std::cos(38 * CV_PI / 180)),
      view1Plane2Offset(2.3 * std::cos(38 * CV_PI / 180)), lensFromWorldRotation(0, 0, 0),
      lensFromWorldTranslation(0, 0, 0)
{
}

namespace {

// The rig of section 3 of the paper (see builtinModel() in io.hpp).
Ptr<ImageFormationModel> createPaperRig()
{
    const double f = 25.0 / 0.006;  // 25 mm lens on 6 um pixels, px
    const Matx33d A(f, 0, 800,
                    0, f, 600,
                    0, 0, 1);
    const Matx<double, 1, 5> D(0.1, 0, 0, 0, 0);
    const double a = 0.1;  // camera 2 turned about y toward camera 1, rad
    const Matx33d R(std::cos(a), 0, std::sin(a),
                    0, 1, 0,
                    -std::sin(a), 0, std::cos(a));
    const Vec3d T = -(R * Vec3d(200, 0, 0));  // camera 2 centred at (200, 0, 0) mm in camera-1 coordinates
    return PinholeRigModel::create(A, D, A, D, Size(1600, 1200), R, T);
}

// The canonical prism endoscope of the specification (PrismModel::Geometry()).
Ptr<ImageFormationModel> createPaperEndoscope() { return PrismModel::create(); }

struct BuiltinModel
{
    const char* name;                    // accepted by builtinModel() and readCalibration()
    Ptr<ImageFormationModel> (*create)();
};

const BuiltinModel kBuiltinModels[] = {
    {"paper-rig", &createPaperRig},
    {"paper-endoscope", &createPaperEndoscope},
    // Further built-in models are added here.
};

}  // namespace

std::vector<String> builtinModelNames()
{
    std::vector<String> names;
    for (const BuiltinModel& b : kBuiltinModels)
        names.push_back(b.name);
    return names;
}

Ptr<ImageFormationModel> builtinModel(const String& name)
{
    String accepted;
    for (const BuiltinModel& b : kBuiltinModels)
    {
        if (name == b.name)
            return b.create();
        accepted += (accepted.empty() ? "" : ", ") + String(b.name);
    }
    CV_Error(Error::StsBadArg, "builtinModel: unknown name '" + name + "'; accepted names: " + accepted);
}

}  // namespace stereo_uncertainty
}  // namespace cv
