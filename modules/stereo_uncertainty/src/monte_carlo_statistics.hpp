// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The statistics of Monte Carlo samples, in one place: what MonteCarloPropagator reports of the points
// (moments and their standard errors, percentile intervals, the Kolmogorov-Smirnov check, the adaptive stop of
// GUM S1 7.9) and what MeasurementPropagator adds for a scalar measurement (shortest coverage interval,
// skewness, histogram). Samples are rows of a matrix Y with a flag per row (failed samples are counted, never
// used); every sum runs in sample order, so the results depend on the samples only, not on the threads.
#ifndef OPENCV_STEREO_UNCERTAINTY_MONTE_CARLO_STATISTICS_HPP
#define OPENCV_STEREO_UNCERTAINTY_MONTE_CARLO_STATISTICS_HPP

#include <vector>

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty/measurements.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

/** Puts the k + 1 smallest and the k + 1 largest values of v at their sorted positions (ranks 0 .. k and
n-1-k .. n-1 hold what a sorted v holds there), the others in between in no order: O(n) + O(k log k), where
the statistics need only order statistics near the ends. Sorts all of v when 2 (k + 1) >= n. */
void sortTails(std::vector<double>& v, size_t k);

//! Quantile q of sorted values, linear interpolation between order statistics (Hyndman-Fan type 7).
double quantileSorted(const std::vector<double>& v, double q);

/** Standard error of the q-quantile from order statistics: the ranks n q -+ sqrt(n q (1-q)) bracket the
quantile with about 68% probability (binomial), so half the distance between those order statistics is
its standard error, with no density estimate. */
double quantileStdErr(const std::vector<double>& v, double q);

//! Per-component mean, standard deviation and percentile bounds of the good samples: 1 x 4d.
Mat monteCarloFigures(const Mat& Y, const std::vector<uchar>& ok, double probability);

//! GUM S1 7.9.4: every figure's 2 s / sqrt(h) over the h batches is at most delta.
bool batchesConverged(const std::vector<Mat>& batchFigures, double delta);

/** The mean (d x 1), covariance (d x d) and MonteCarloStatistics of all samples (failed ones counted, not
used), in sample order. The samples are the rows of the blocks, one after the other (one block in the fixed
mode, one per batch in the adaptive one), ok their flags (one per row of all blocks). The blocks are consumed:
their good rows are compacted in place, so the samples are never held twice (with keepSamples and several
blocks, they are moved into one matrix block by block, each released once copied). Returns
STATUS_NO_CONVERGENCE (and only the counts) when fewer than 2 samples succeeded, else STATUS_OK.
mahalanobisTest = false skips the Kolmogorov-Smirnov test of the squared Mahalanobis distances against
chi2(d) (ksStatistic, ksCriticalValue and mahalanobis stay 0 / empty). */
int summarizeMonteCarlo(std::vector<Mat>& blocks, const std::vector<uchar>& ok, double probability,
                        bool keepSamples, Mat& mean, Mat& covariance, MonteCarloStatistics& stats,
                        bool mahalanobisTest = true);

/** The shortest coverage interval of samples v (JCGM 101:2008, GUM S1 7.7.2): of the intervals
[v_(i), v_(i+q)], q = round(P n), the shortest, with the standard errors of its bounds (those of the sample
quantiles at their ranks). Reorders v: sorts the tails it needs (sortTails()), not all of it. */
void shortestCoverageInterval(std::vector<double>& v, double probability, Interval& interval,
                              double& stderrLower, double& stderrUpper);

/** Sample skewness m3 / m2^1.5 of v and its standard error (delta method); both 0 when v has no spread. */
void sampleSkewness(const std::vector<double>& v, double& skewness, double& stderrSkewness);

/** Histogram of samples v (in any order) over [min, max] in `bins` equal bins: counts 1 x bins CV_32S,
edges 1 x (bins + 1) CV_64F. */
void histogram(const std::vector<double>& v, int bins, Mat& counts, Mat& edges);

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_MONTE_CARLO_STATISTICS_HPP
