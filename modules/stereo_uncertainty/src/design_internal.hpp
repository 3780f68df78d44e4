// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// What the design criterion and the optimizer share: a validated (volume, criterion, errors) setup that
// judges designs.
#ifndef OPENCV_STEREO_UNCERTAINTY_DESIGN_INTERNAL_HPP
#define OPENCV_STEREO_UNCERTAINTY_DESIGN_INTERNAL_HPP

#include "opencv2/stereo_uncertainty/design.hpp"
#include "opencv2/stereo_uncertainty/measurements.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

/** The working volume, criterion and errors of a design study, checked once (throws naming the field); then
evaluate() judges any design of the study (evaluateDesign() of the public API). */
struct DesignSetup
{
    DesignSetup(const Ptr<SystemDesign>& design, InputArray volumePoints, const DesignCriterion& criterion,
                const InputErrors& errors);
    //! evaluateDesign(d, volume, criterion, errors); thread-safe.
    DesignEvaluation evaluate(const Ptr<SystemDesign>& d) const;
    //! Point j of the working volume, mm.
    Vec3d volumePoint(int j) const;
    //! DESIGN_SEGMENT_INTERVAL: the test segment's ends at point j, 2 x 3 CV_64F, mm.
    Mat segmentEnds(int j) const;

    Ptr<SystemDesign> design;           //!< the design the setup was made with
    Mat volume;                          //!< K x 3 CV_64F, mm
    DesignCriterion criterion;
    InputErrors errors;
    Vec3d halfSegment;                   //!< DESIGN_SEGMENT_INTERVAL: half the test segment, mm
    Ptr<ErrorPropagator> propagator;     //!< the criterion's method
    Ptr<MeasurementPropagator> measurementPropagator;  //!< DESIGN_SEGMENT_INTERVAL: its moments
    Ptr<Measurement> segment;            //!< DESIGN_SEGMENT_INTERVAL: SegmentLength
};

/** The violation a design's createModel() failure means: DESIGN_TOTAL_INTERNAL_REFLECTION when PrismModel::create()
rejected a geometry whose central ray is totally reflected (its message says so), else DESIGN_INVALID_GEOMETRY. */
int modelFailure(const cv::Exception& e);

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_DESIGN_INTERNAL_HPP
