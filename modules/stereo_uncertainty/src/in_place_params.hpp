// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Models whose calibration parameters k can be replaced in place: the propagators' inner loops (one drawn
// calibration per Monte Carlo sample or sigma point) update one copy of the model per thread instead of
// building a new model by withParams(), which validates with named error messages and allocates.
#ifndef OPENCV_STEREO_UNCERTAINTY_IN_PLACE_PARAMS_HPP
#define OPENCV_STEREO_UNCERTAINTY_IN_PLACE_PARAMS_HPP

#include "opencv2/stereo_uncertainty/models.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

//! Implemented by the module's models next to ImageFormationModel.
class InPlaceParams
{
public:
    virtual ~InPlaceParams() {}
    //! A copy of the model, to be updated by assignParams() (one per thread).
    virtual Ptr<ImageFormationModel> copyForUpdates() const = 0;
    /** Sets the numParams() parameters k, with the same result as withParams(k). False where withParams(k) would
    throw; the model is then not to be used until the next call that returns true. */
    virtual bool assignParams(const double* k) = 0;
};

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_IN_PLACE_PARAMS_HPP
