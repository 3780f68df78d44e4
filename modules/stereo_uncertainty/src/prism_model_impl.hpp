// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The prism endoscope model's implementation class, shared by its two files: prism_model.cpp (the
// geometry, its validation, the parameter vector k and the file format) and prism_trace.cpp (the ray
// tracing: back-projection with analytic Jacobians, the ray-aiming start, and the forward map by ray aiming).
#ifndef OPENCV_STEREO_UNCERTAINTY_PRISM_MODEL_IMPL_HPP
#define OPENCV_STEREO_UNCERTAINTY_PRISM_MODEL_IMPL_HPP

#include <Eigen/Core>

#include "opencv2/stereo_uncertainty/models.hpp"
#include "in_place_params.hpp"
#include "persistence.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {
namespace prism {

typedef Eigen::Vector3d V3;
typedef Eigen::Vector2d V2;
typedef Eigen::Matrix3d M3;

// The parameter vector k (PrismModel::paramNames() order).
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
inline int paramIndexOf(int localCol, int view)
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
inline Eigen::Matrix<double, 10, 1> cubicTerms(double a, double b)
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

class PrismModelImpl CV_FINAL : public PrismModel, public detail::InPlaceParams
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

    // ---- detail::InPlaceParams ----
    Ptr<ImageFormationModel> copyForUpdates() const CV_OVERRIDE { return makePtr<PrismModelImpl>(*this); }
    bool assignParams(const double* k) CV_OVERRIDE;

    // ---- PrismModel ----
    Geometry getGeometry() const CV_OVERRIDE { return g_; }

    // ---- Algorithm ----
    void write(FileStorage& fs) const CV_OVERRIDE;
    void read(const FileNode& fn) CV_OVERRIDE;
    //! The module's format at the root of the file (see detail::saveAtRoot).
    void save(const String& filename) const CV_OVERRIDE { detail::saveAtRoot(*this, filename); }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.PrismModel"; }

private:
    void setGeometry(const Geometry& g, const PrismModelImpl* startsOf = 0);
    //! g_'s lensFromWorld pose and R_, dR_ (Rodrigues, only when rotationChanged), t_, identityE_ from it.
    void setPose(const Vec3d& rotation, const Vec3d& translation, bool rotationChanged);
    /** The geometry of parameters p (withParams()); false with `bad` the first entry withParams() rejects. With
    reuseK, the normal of a plane whose angles are those of reuseK bit for bit is taken from reuseG, the geometry
    of reuseK (assignParams(): the same tangents again otherwise). */
    bool geometryFromParams(const double* p, Geometry& g, int& bad, const double* reuseK = 0,
                            const Geometry* reuseG = 0) const;
    //! A view's planes (validated) into ch_ and `stored` (setGeometry(), assignParams()).
    void setChannel(int view, const Plane planes[2], Geometry& stored);
    //! The centre pixel's ray of a view traced through its channel; throws when it misses a plane.
    void traceCentre(int view);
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
    Geometry assigned_;          // the geometry of the last assignParams() (from its parameters), when
    bool haveAssigned_ = false;  // no setGeometry() came after it: the next may then move the pose alone
    double assignedK_[NUM_PARAMS];  // and those parameters (valid with haveAssigned_)
};

}  // namespace prism
}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_PRISM_MODEL_IMPL_HPP
