// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The exact range of a measurement over a confidence ellipsoid of its points (ANALYSIS_ELLIPSOID): in the
// whitened coordinates w (y = center + S w) the ellipsoid is the ball |w| <= rho.
#ifndef OPENCV_STEREO_UNCERTAINTY_MEASUREMENT_RANGE_HPP
#define OPENCV_STEREO_UNCERTAINTY_MEASUREMENT_RANGE_HPP

#include <Eigen/Core>

#include "opencv2/stereo_uncertainty/measurements.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

//! Marks SegmentLength's implementation: its range over a ball has the exact secular-equation solution.
class ExactSegmentRange
{
public:
    virtual ~ExactSegmentRange() {}
};

/** Exact min and max of |a + D w| over |w| <= rho (D is 3 x k): with D = U diag(s) V^T (thin SVD) and
t = V^T w, |a + D w|^2 = sum_i (a'_i + s_i t_i)^2 + |a_perp|^2 (a' = U^T a), a quadratic over the ball
|t| <= rho. Max: on the sphere, t_i = s_i a'_i / (mu - s_i^2) with mu > max s_i^2 the root of the secular
equation sum_i s_i^2 a'_i^2 / (mu - s_i^2)^2 = rho^2 (or mu = max s_i^2 in the "hard case" a'_1 = 0). Min: |a_perp|
when the zero of the quadratic is inside, else t_i = -s_i a'_i / (s_i^2 + nu), nu > 0 the root of
sum_i s_i^2 a'_i^2 / (s_i^2 + nu)^2 = rho^2. The roots are bracketed and found by bisection to machine precision.
argMin/argMax (optional) receive the minimizing/maximizing w (k values). */
void normRangeOverBall(const Eigen::Vector3d& a, const Eigen::MatrixXd& D, double rho, double& lo, double& hi,
                       Eigen::VectorXd* argMin = 0, Eigen::VectorXd* argMax = 0);

/** Min and max of r(center + S w) over |w| <= rho for any measurement (S is 3M x k): exact for SegmentLength,
else the multi-start projected Newton method of ANALYSIS_ELLIPSOID. Returns a #MeasurementStatus
(MEASUREMENT_DEGENERATE when r or its gradient is undefined at the centre; MEASUREMENT_NOT_FINITE when center,
S, r(center) or a bound is not finite: lo and hi are then not valid). */
int measurementRangeOverBall(const Measurement& measurement, int numPoints, const Eigen::VectorXd& center,
                             const Eigen::MatrixXd& S, double rho, double& lo, double& hi);

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_MEASUREMENT_RANGE_HPP
