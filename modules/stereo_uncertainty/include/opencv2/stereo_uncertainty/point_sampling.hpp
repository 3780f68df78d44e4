// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_POINT_SAMPLING_HPP
#define OPENCV_STEREO_UNCERTAINTY_POINT_SAMPLING_HPP

#include "opencv2/stereo_uncertainty/propagation.hpp"

namespace cv {
namespace stereo_uncertainty {

//! @addtogroup stereo_uncertainty_propagation
//! @{

/** @brief Point sampling: the distribution of a function of the points from the points' joint Gaussian
(METHOD_POINT_SAMPLING), for skewed measurements at a small fraction of Monte Carlo's cost.

The triangulated points are near-Gaussian (the paper's and the reproduction's Fig. 7) while a measurement r of
them bends: a segment whose length is comparable to its end points' depth error has a skewed, biased length
even though each end point is Gaussian. This method therefore
1. estimates the joint mean (with the point bias) and covariance of the M points (3M x 3M, correlated through
   the calibration error) with a point propagator: the unscented transform by default, 2m + 1 triangulations;
2. draws Params::numSamples samples y = mean + W z of that Gaussian (W W^T = covariance, along its principal
   axes) by randomized quasi-Monte Carlo: z = Phi^-1(u), u the first points of a Sobol sequence (Joe and Kuo's
   direction numbers) under a random digital shift, in 8 independently shifted replicates; and evaluates only
   the cheap function g(y) (r, a few nanoseconds) on each: no triangulation per sample;
3. reports the sample mean, covariance and MonteCarloStatistics of g (percentile interval with the standard
   errors of its bounds; MeasurementPropagator adds the shortest interval, skewness and histogram).

The standard errors it reports are those of its own sampling (its numerical precision), not of a Monte Carlo
of the triangulation: for the mean, sigma and the percentile bounds the scatter of the 8 replicates' own figures
over sqrt(8) (the i.i.d. formulas would overstate them several times for these points); for the shortest
interval and the skewness the i.i.d. formulas, an upper bound. What it cannot see is the points' own
non-Gaussianity (the depth of a point is about 1/disparity, skewed when the disparity's error is not small
against the disparity): the check is the points' skewness predicted from their bias,
FunctionUncertainty::pointSkewness (MeasurementUncertainty::pointSkewness).
Above Params::maxPointSkewness the result is still returned, with STATUS_OK, and flagged:
FunctionUncertainty::nonGaussianPoints (MeasurementUncertainty::nonGaussianPoints). The default limit, 0.4, is
where the mean's error against a 10^6-sample Monte Carlo reached 0.05 sigma on the reproduction's segments;
see @ref stereo_uncertainty_methods_point_sampling for the measured errors.

propagatePoints() of this propagator gives the point propagator's mean and covariance up to sampling noise.
Replicate r's shifts come from a cv::RNG stream seeded from Params::seed, so the results depend on the seed only,
not on the number of threads. A points' covariance that is not positive semi-definite beyond rounding (a UT with
negative centre weights) gives STATUS_NEGATIVE_VARIANCE; more than 3667 point coordinates (the Sobol table's
dimensions) throw cv::Exception (StsOutOfRange).

**Thread safety.** Immutable after create(); the const methods may be called concurrently.
 */
class CV_EXPORTS_W PointSamplingPropagator : public ErrorPropagator
{
public:
    //! Samples, seed and intervals.
    struct CV_EXPORTS_W_SIMPLE Params
    {
        //! The defaults below.
        CV_WRAP Params() : numSamples(4096), seed(20181206), probability(0.9545), keepSamples(false), maxPointSkewness(0.4) {}
        /** Samples of the points' Gaussian, >= 2 (8 replicates of numSamples / 8 Sobol points from 16 on; a
        power of 2 times 8 keeps every replicate a complete net). Default 4096: on the reproduction's 64 segment
        experiments its sampling error (the scatter over 20 seeds) is at most 0.03 of the goal for the mean
        (0.05 sigma), 0.22 for sigma (3%) and 0.25 for a bound (5% of the width); 2*10^4 independent draws,
        the former default, had 0.19, 0.50 and 0.29. */
        CV_PROP_RW int numSamples;
        CV_PROP_RW int seed;            //!< random seed. Default 20181206.
        CV_PROP_RW double probability;  //!< P of the percentile intervals, in (0, 1). Default 0.9545.
        CV_PROP_RW bool keepSamples;    //!< keep the samples of g in MonteCarloStatistics::samples. Default false.
        /** The limit of the Gaussian-points check: a pointSkewness above it sets nonGaussianPoints (the result is
        returned all the same), >= 0. Default 0.4: on the reproduction's segments the mean's error reached
        0.05 sigma (the goal) at a check of 0.44-0.45 on both systems (sigma's error 1.2%, the bounds' 1%). */
        CV_PROP_RW double maxPointSkewness;
    };

    /** @param params the sampling.
    @param pointPropagator the propagator of the points' joint mean and covariance; empty (default): an
    UnscentedPropagator with the paper's parameters (alpha = 1, beta = 0, kappa = 4).
    @throws cv::Exception (StsOutOfRange) naming the field for numSamples < 2, a probability outside (0, 1) or a
    maxPointSkewness that is negative or not finite. */
    CV_WRAP static Ptr<PointSamplingPropagator> create(const PointSamplingPropagator::Params& params = PointSamplingPropagator::Params(),
                                                       const Ptr<ErrorPropagator>& pointPropagator = Ptr<ErrorPropagator>());
    //! The parameters it was created with.
    CV_WRAP virtual PointSamplingPropagator::Params getParams() const = 0;
    //! The propagator of the points' Gaussian.
    CV_WRAP virtual Ptr<ErrorPropagator> getPointPropagator() const = 0;
};

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_POINT_SAMPLING_HPP
