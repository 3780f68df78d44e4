// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The statistics of Monte Carlo samples, in one place: what MonteCarloPropagator reports of the points
// (moments and their standard errors, percentile intervals, the Kolmogorov-Smirnov check, the adaptive stop of
// GUM S1 7.9) and what MeasurementPropagator adds for a scalar measurement (shortest coverage interval,
// skewness, histogram). Samples are rows of a matrix Y with a flag per row (failed samples are counted, never
// used); the sums run over fixed chunks of the samples in sample order, added in chunk order (in parallel, the
// split a function of the sample count and dimension only), so the results depend on the samples only, not on
// the threads.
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
used), with cv::parallel_for_ over fixed chunks of the good samples (partial sums added in chunk order: the
same result for any number of threads, and for any split of the same samples into blocks). The samples are the rows of the blocks, one after the other (one block in the fixed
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

/** The standard normal quantile Phi^-1(p), 0 < p < 1: Wichura's algorithm AS 241 (PPND16, Appl. Statist. 37,
477-484, 1988), relative error about 1e-16. Point sampling needs one per coordinate of every sample;
boost::math::quantile costs 4x as much (callgrind: its double rational approximations run in long double).
Inline: the test compares it with boost::math::quantile. */
inline double standardNormalQuantile(double p)
{
    const double q = p - 0.5;
    if (std::abs(q) <= 0.425)
    {
        const double r = 0.180625 - q * q;
        return q * (((((((r * 2509.0809287301226727 + 33430.575583588128105) * r + 67265.770927008700853) * r +
                         45921.953931549871457) * r + 13731.693765509461125) * r + 1971.5909503065514427) * r +
                      133.14166789178437745) * r + 3.387132872796366608) /
               (((((((r * 5226.495278852854561 + 28729.085735721942674) * r + 39307.89580009271061) * r +
                    21213.794301586595867) * r + 5394.1960214247511077) * r + 687.1870074920579083) * r +
                 42.313330701600911252) * r + 1.0);
    }
    double r = std::sqrt(-std::log(q < 0 ? p : 1.0 - p)), v;
    if (r <= 5.0)
    {
        r -= 1.6;
        v = (((((((r * 7.7454501427834140764e-4 + 0.0227238449892691845833) * r + 0.24178072517745061177) * r +
                 1.27045825245236838258) * r + 3.64784832476320460504) * r + 5.7694972214606914055) * r +
              4.6303378461565452959) * r + 1.42343711074968357734) /
            (((((((r * 1.05075007164441684324e-9 + 5.475938084995344946e-4) * r + 0.0151986665636164571966) * r +
                 0.14810397642748007459) * r + 0.68976733498510000455) * r + 1.6763848301838038494) * r +
              2.05319162663775882187) * r + 1.0);
    }
    else
    {
        r -= 5.0;
        v = (((((((r * 2.01033439929228813265e-7 + 2.71155556874348757815e-5) * r + 0.0012426609473880784386) * r +
                 0.026532189526576123093) * r + 0.29656057182850489123) * r + 1.7848265399172913358) * r +
              5.4637849111641143699) * r + 6.6579046435011037772) /
            (((((((r * 2.04426310338993978564e-15 + 1.4215117583164458887e-7) * r + 1.8463183175100546818e-5) * r +
                 7.868691311456132591e-4) * r + 0.0148753612908506148525) * r + 0.13692988092273580531) * r +
              0.59983220655588793769) * r + 1.0);
    }
    return q < 0 ? -v : v;
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_MONTE_CARLO_STATISTICS_HPP
