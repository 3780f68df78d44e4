// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_BUDGET_HPP
#define OPENCV_STEREO_UNCERTAINTY_BUDGET_HPP

#include <vector>

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty/measurements.hpp"
#include "opencv2/stereo_uncertainty/propagation.hpp"

namespace cv {
namespace stereo_uncertainty {

//! @addtogroup stereo_uncertainty_budget
//! @{

/** @brief Which input makes the error: the linearized variance of triangulated points (or of a measurement)
split by input group, and the sensitivity to every input.

With the inputs q = (p, k) (the stacked image points, then the calibration parameters) and their covariance
Sigma_q = diag(Sigma_p, Sigma_k) (p and k independent, as everywhere in the module), linearization gives for
each output y_a (a point coordinate, or the measurement r)
\f[ \sigma_a^2 = \sum_{i,j} S_{ai} (\Sigma_q)_{ij} S_{aj}, \qquad S = \partial y / \partial q, \f]
S = dx^/dp, dx^/dk by the implicit function theorem (LinearizationPropagator, eq. (8)-(10) of @cite Gorevoy2018)
and, for a measurement, times the gradient of r (eq. (11)). The inputs are partitioned into groups; the terms
(i, j) with both inputs in group g are that group's variance, the terms with i and j in different groups are
the correlation term. So
\f[ \sigma_a^2 = \sum_g \sigma_{a,g}^2 + \rho_a \f]
exactly, and when no two groups are correlated (\f$\rho = 0\f$: each view's image errors independent, and
Sigma_k without correlations between groups) setting a group's covariance to zero lowers the variance by
exactly its share. With correlated groups, zeroing group g removes its own variance and its cross terms.

**Groups** (in this order; the calibration groups only when InputErrors::paramCov is given):
- "view<i>.image" for each view i: the image errors of view i (of every point);
- PinholeRigModel, per view i: "view<i>.intrinsics" (fx fy cx cy skew), "view<i>.distortion" (the
  distortion coefficients, if any), "view<i>.pose" (rx ry rz tx ty tz);
- PrismModel: "intrinsics" (fx fy cx cy skew), "distortion" (k1 k2), "glass_index", "plane1.view0",
  "plane1.view1", "plane2.view0", "plane2.view1" (each plane's two normal angles and offset),
  "lens_from_world";
- any other model: one group "calibration".

**Sensitivities** (mrcal-style): d y / d q for every input, in the output's unit per the input's unit: px for
image coordinates and for fx fy cx cy skew, **mrad** for rotations and angles (the rotation vectors, the prism's
normal angles, the sensor tilt tau), mm for translations and offsets, 1 for dimensionless parameters (distortion
coefficients, the glass index): so "mm/px", "mm/mrad", "mm/mm", "mm/1".
 */
struct CV_EXPORTS_W_SIMPLE ErrorBudget
{
    CV_WRAP ErrorBudget() : status(STATUS_OK) {}
    //! STATUS_OK, or the #Status of the point that is not seen or not triangulated (the other fields are empty).
    CV_PROP_RW int status;
    //! The outputs: "x", "y", "z" for one point, "point<j>.x", ... for M points, or the measurement's kind.
    CV_PROP_RW std::vector<String> outputs;
    CV_PROP_RW String outputUnit;      //!< "mm", or the measurement's unit (e.g. "rad" for an angle)
    CV_PROP_RW Mat total;              //!< 1 x d CV_64F: the linearized variance of each output (unit^2)
    CV_PROP_RW std::vector<String> groups;  //!< the input groups, in the order above
    CV_PROP_RW Mat variances;          //!< G x d CV_64F: each group's own contribution to each output's variance
    CV_PROP_RW Mat shares;             //!< G x d CV_64F: variances / total (0 where total is 0)
    CV_PROP_RW Mat correlation;        //!< 1 x d CV_64F: the cross-group terms (total - sum of variances)
    //! The inputs: "view<i>.u", "view<i>.v" (one point) or "point<j>.view<i>.u", ..., then paramNames().
    CV_PROP_RW std::vector<String> inputs;
    CV_PROP_RW std::vector<String> inputUnits;   //!< "px", "mrad", "mm" or "1" per input
    CV_PROP_RW std::vector<int> inputGroups;     //!< the group of each input (index into groups; -1: no group, no variance)
    CV_PROP_RW Mat inputSigmas;        //!< I x 1 CV_64F: the input's standard deviation in its unit (0: fixed)
    CV_PROP_RW Mat sensitivities;      //!< I x d CV_64F: d output / d input, output unit per input unit
};

/** @brief The error budget of world points measured together, or of a measurement made from them.

The true world points are projected into every view (the design-stage setting: the true image points, zero
residual, so the linearization is the exact Gauss-Newton form) and the budget is that of the linearization at
the triangulated points.
@param triangulator the algorithm T (its model, cost and weights).
@param worldPoints M x 3 true world points (world frame, mm).
@param errors the image errors (per point or stacked, as for ErrorPropagator) and optionally the calibration
errors.
@param measurement optional: the budget of r(points) instead of the points (M must be its number of points).
@return the budget; a point that a view does not see (or cannot be triangulated) gives its #Status.
@throws cv::Exception as ErrorPropagator::propagatePoints() for errors of the wrong size or not PSD, and
(StsBadSize) naming `worldPoints` for a wrong number of points for the measurement.
 */
CV_EXPORTS_W ErrorBudget computeErrorBudget(const Ptr<Triangulator>& triangulator, InputArray worldPoints,
                                            const InputErrors& errors,
                                            const Ptr<Measurement>& measurement = Ptr<Measurement>());

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_BUDGET_HPP
