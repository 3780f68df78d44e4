// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Where a model's back-projection is known to succeed without running it, and its projection's geometric tests
// alone: Monte Carlo's linear start (PointSetProblem::LinearStart, point_set_problem.hpp) skips T's back-projections,
// which are T's check of the image points, only for pixels that pass the first, and checks its result with the
// second.
#ifndef OPENCV_STEREO_UNCERTAINTY_BACKPROJECTION_DOMAIN_HPP
#define OPENCV_STEREO_UNCERTAINTY_BACKPROJECTION_DOMAIN_HPP

#include "opencv2/stereo_uncertainty/models.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

//! Implemented by the module's models next to ImageFormationModel (PinholeRigModel).
class BackprojectionDomain
{
public:
    virtual ~BackprojectionDomain() {}
    /** True when backprojectPoint(view, imagePoint) certainly returns STATUS_OK; false says nothing (the caller
    back-projects). */
    virtual bool backprojectsCertainly(int view, const Vec2d& imagePoint) const = 0;
    /** projectPoint()'s geometric tests of a world point X (in front of the view, inside the radius where its
    distortion folds) without forming the pixel: false where projectPoint(view, X) would fail on them. */
    virtual bool imagesPoint(int view, const Vec3d& X) const = 0;
};

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_BACKPROJECTION_DOMAIN_HPP
