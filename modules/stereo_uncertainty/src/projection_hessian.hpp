// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Second derivatives of a model's projection by the world point, in closed form: the linearization propagator's
// Hessian of the reprojection cost at a non-zero residual, H = Rx^T Rx + sum_b (W^T r)_b d2p^_b/dx2, needs them
// (linearization_propagator.cpp). A model without them is differentiated numerically there.
#ifndef OPENCV_STEREO_UNCERTAINTY_PROJECTION_HESSIAN_HPP
#define OPENCV_STEREO_UNCERTAINTY_PROJECTION_HESSIAN_HPP

#include "opencv2/stereo_uncertainty/models.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

//! Implemented by the module's models next to ImageFormationModel (PinholeRigModel).
class ProjectionHessian
{
public:
    virtual ~ProjectionHessian() {}
    /** The Hessian d2 (w^T p(X)) / dX2 (3x3, symmetric, world frame) of the weighted sum of the two
    coordinates of p(X) = projectPoint(view, X), by the point; projectPoint()'s status. */
    virtual int projectPointHessian(int view, const Vec3d& X, const Vec2d& w, Matx33d& hessian) const = 0;

    /** One view's term of the reprojection cost with a diagonal whitener diag(c) (TriangulationProblem::hessian()):
    the whitened residual r = c .* (p(X) - observed), Rx = diag(c) dp/dX and the Hessian of w^T p(X) with
    w = c .* r, the same values as projectPoint() and projectPointHessian() and those products, in one call (which
    may share their work); projectPoint()'s status, then projectPointHessian()'s. */
    virtual int projectPointWithHessian(int view, const Vec3d& X, const Vec2d& observed, const Vec2d& c, Vec2d& r,
                                        Matx23d& Rx, Matx33d& hessian) const = 0;
};

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_PROJECTION_HESSIAN_HPP
