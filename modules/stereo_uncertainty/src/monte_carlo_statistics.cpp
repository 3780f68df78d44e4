// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "precomp.hpp"
#include "monte_carlo_statistics.hpp"

#include <boost/math/distributions/chi_squared.hpp>

namespace cv {
namespace stereo_uncertainty {
namespace detail {

//! Sorted good values of column c (all rows when ok is empty).
static std::vector<double> sortedColumn(const Mat& Y, const std::vector<uchar>& ok, int c)
{
    std::vector<double> v;
    v.reserve(Y.rows);
    for (int i = 0; i < Y.rows; ++i)
        if (ok.empty() || ok[i])
            v.push_back(Y.ptr<double>(i)[c]);
    std::sort(v.begin(), v.end());
    return v;
}

double quantileSorted(const std::vector<double>& v, double q)
{
    q = std::min(1.0, std::max(0.0, q));
    const double h = (v.size() - 1) * q;
    const size_t lo = (size_t)std::floor(h);
    const size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - lo) * (v[hi] - v[lo]);
}

double quantileStdErr(const std::vector<double>& v, double q)
{
    const double n = (double)v.size(), s = std::sqrt(q * (1 - q) / n);
    return 0.5 * (quantileSorted(v, q + s) - quantileSorted(v, q - s));
}

Mat monteCarloFigures(const Mat& Y, const std::vector<uchar>& ok, double probability)
{
    const int d = Y.cols;
    Mat f(1, 4 * d, CV_64F, Scalar(std::numeric_limits<double>::quiet_NaN()));
    for (int c = 0; c < d; ++c)
    {
        const std::vector<double> v = sortedColumn(Y, ok, c);
        if (v.size() < 2)
            continue;
        double sum = 0, sq = 0;
        for (double x : v)
            sum += x;
        const double mean = sum / v.size();
        for (double x : v)
            sq += (x - mean) * (x - mean);
        f.at<double>(c) = mean;
        f.at<double>(d + c) = std::sqrt(sq / (v.size() - 1));
        f.at<double>(2 * d + c) = quantileSorted(v, 0.5 * (1 - probability));
        f.at<double>(3 * d + c) = quantileSorted(v, 0.5 * (1 + probability));
    }
    return f;
}

bool batchesConverged(const std::vector<Mat>& batchFigures, double delta)
{
    const int h = (int)batchFigures.size(), nf = batchFigures[0].cols;
    for (int c = 0; c < nf; ++c)
    {
        double sum = 0, sq = 0;
        for (const Mat& f : batchFigures)
            sum += f.at<double>(c);
        const double mean = sum / h;
        for (const Mat& f : batchFigures)
            sq += (f.at<double>(c) - mean) * (f.at<double>(c) - mean);
        const double s = std::sqrt(sq / (h - 1));
        if (!(2 * s / std::sqrt((double)h) <= delta))
            return false;
    }
    return true;
}

//! Moves the good rows of each block to its top, in order, and cuts the block to them: no copy of the samples.
static int compactGoodRows(std::vector<Mat>& blocks, const std::vector<uchar>& ok)
{
    int n = 0;
    size_t s = 0;
    for (Mat& Y : blocks)
    {
        CV_Assert(Y.type() == CV_64F && (Y.rows == 0 || Y.isContinuous()));
        const size_t rowBytes = Y.cols * sizeof(double);
        int r = 0;
        for (int i = 0; i < Y.rows; ++i, ++s)
            if (ok[s])
            {
                if (r != i)
                    std::memcpy(Y.ptr(r), Y.ptr(i), rowBytes);  // r < i: rows never overlap
                ++r;
            }
        Y = Y.rowRange(0, r);
        n += r;
    }
    CV_Assert(s == ok.size());
    return n;
}

//! f(y) for every row y of the blocks, in order.
template <typename F>
static void forEachRow(const std::vector<Mat>& blocks, F f)
{
    for (const Mat& Y : blocks)
        for (int i = 0; i < Y.rows; ++i)
            f(Y.ptr<double>(i));
}

//! Sorted values of column c of all rows of the blocks.
static std::vector<double> sortedColumn(const std::vector<Mat>& blocks, int n, int c)
{
    std::vector<double> v;
    v.reserve(n);
    forEachRow(blocks, [&](const double* y) { v.push_back(y[c]); });
    std::sort(v.begin(), v.end());
    return v;
}

int summarizeMonteCarlo(std::vector<Mat>& blocks, const std::vector<uchar>& ok, double probability,
                        bool keepSamples, Mat& meanOut, Mat& covariance, MonteCarloStatistics& mc,
                        bool mahalanobisTest)
{
    CV_Assert(!blocks.empty());
    const int d = blocks[0].cols;
    mc.numSamples = (int)ok.size();
    mc.numFailed = (int)std::count(ok.begin(), ok.end(), 0);
    mc.probability = probability;
    const int n = compactGoodRows(blocks, ok);  // the good samples, in sample order, where they were drawn
    CV_Assert(n == mc.numSamples - mc.numFailed);
    if (n < 2)
        return STATUS_NO_CONVERGENCE;
    if (keepSamples && blocks.size() > 1)
    {
        // The caller keeps the samples: one n x d matrix, each block released once copied (no second copy).
        Mat all(n, d, CV_64F);
        int r = 0;
        for (Mat& Y : blocks)
        {
            Y.copyTo(all.rowRange(r, r + Y.rows));
            r += Y.rows;
            Y.release();
        }
        blocks.assign(1, all);
    }
    // Two passes, in sample order: deterministic for a given seed. Plain loops: n is up to 10^6-10^7.
    Mat mean = Mat::zeros(1, d, CV_64F);
    double* mu = mean.ptr<double>();
    forEachRow(blocks, [&](const double* y) {
        for (int c = 0; c < d; ++c)
            mu[c] += y[c];
    });
    for (int c = 0; c < d; ++c)
        mu[c] /= n;
    Mat C = Mat::zeros(d, d, CV_64F), m4 = Mat::zeros(1, d, CV_64F);
    std::vector<double> e(d);
    forEachRow(blocks, [&](const double* y) {
        for (int c = 0; c < d; ++c)
            e[c] = y[c] - mu[c];
        for (int a = 0; a < d; ++a)
        {
            double* row = C.ptr<double>(a);
            for (int b = 0; b < d; ++b)
                row[b] += e[a] * e[b];
            m4.at<double>(a) += e[a] * e[a] * e[a] * e[a];
        }
    });
    C /= (n - 1);
    m4 /= n;
    meanOut = mean.t();
    covariance = C;
    mc.stderrMean.create(d, 1, CV_64F);
    mc.stderrSigma.create(d, 1, CV_64F);
    mc.lower.create(d, 1, CV_64F);
    mc.upper.create(d, 1, CV_64F);
    mc.stderrLower.create(d, 1, CV_64F);
    mc.stderrUpper.create(d, 1, CV_64F);
    const double qlo = 0.5 * (1 - probability), qhi = 0.5 * (1 + probability);
    for (int c = 0; c < d; ++c)
    {
        const double var = C.at<double>(c, c), sd = std::sqrt(var);
        mc.stderrMean.at<double>(c) = sd / std::sqrt((double)n);
        // Var(s^2) = (m4 - s^4 (n-3)/(n-1)) / n for any distribution; s.e.(s) = s.e.(s^2) / (2 s).
        const double varS2 = std::max(0.0, (m4.at<double>(c) - var * var * (n - 3.0) / (n - 1.0)) / n);
        mc.stderrSigma.at<double>(c) = sd > 0 ? std::sqrt(varS2) / (2 * sd) : 0.0;
        const std::vector<double> v = sortedColumn(blocks, n, c);
        mc.lower.at<double>(c) = quantileSorted(v, qlo);
        mc.upper.at<double>(c) = quantileSorted(v, qhi);
        mc.stderrLower.at<double>(c) = quantileStdErr(v, qlo);
        mc.stderrUpper.at<double>(c) = quantileStdErr(v, qhi);
    }
    // Squared Mahalanobis distances against chi2(d): the Kolmogorov-Smirnov distance.
    Mat Cinv;
    if (mahalanobisTest && invert(C, Cinv, DECOMP_CHOLESKY) != 0)
    {
        Mat d2(n, 1, CV_64F);
        int i = 0;
        forEachRow(blocks, [&](const double* y) {
            for (int c = 0; c < d; ++c)
                e[c] = y[c] - mu[c];
            double q = 0;
            for (int a = 0; a < d; ++a)
            {
                const double* row = Cinv.ptr<double>(a);
                double t = 0;
                for (int b = 0; b < d; ++b)
                    t += row[b] * e[b];
                q += e[a] * t;
            }
            d2.at<double>(i++) = q;
        });
        std::vector<double> sorted(d2.begin<double>(), d2.end<double>());
        std::sort(sorted.begin(), sorted.end());
        const boost::math::chi_squared_distribution<double> chi2((double)d);
        double D = 0;
        for (int k = 0; k < n; ++k)
        {
            const double F = boost::math::cdf(chi2, std::max(0.0, sorted[k]));
            D = std::max(D, std::max((k + 1.0) / n - F, F - (double)k / n));
        }
        mc.ksStatistic = D;
        // Kolmogorov's asymptotic 1% value for a fully specified distribution. Here the mean and covariance are
        // estimated from the same samples (the Lilliefors situation), which makes D smaller: simulated 1% values
        // are ~1.23/sqrt(n) for d = 3, so this bound is conservative (rejects less often than 1%).
        mc.ksCriticalValue = 1.628 / std::sqrt((double)n);
        if (keepSamples)
            mc.mahalanobis = d2;
    }
    if (keepSamples)
        mc.samples = blocks[0];  // the good rows of the one block (its buffer, shared; no copy)
    return STATUS_OK;
}

void shortestCoverageInterval(const std::vector<double>& v, double probability, Interval& interval,
                              double& stderrLower, double& stderrUpper)
{
    const int n = (int)v.size();
    // GUM S1 7.7.2: q = int(P n + 1/2) samples apart; the shortest of [y_(i), y_(i+q)].
    int q = (int)std::floor(probability * n + 0.5);
    q = std::min(std::max(q, 1), n - 1);
    int best = 0;
    for (int i = 1; i + q < n; ++i)
        if (v[i + q] - v[i] < v[best + q] - v[best])
            best = i;
    interval = Interval(v[best], v[best + q], probability);
    stderrLower = quantileStdErr(v, best / (n - 1.0));
    stderrUpper = quantileStdErr(v, (best + q) / (n - 1.0));
}

void sampleSkewness(const std::vector<double>& v, double& skewness, double& stderrSkewness)
{
    // Skewness g = m3 / m2^1.5 and its delta-method standard error: with d = x - mean, the influence function
    // of g is (d^3 - m3 - 3 m2 d) / m2^1.5 - 1.5 m3 / m2^2.5 (d^2 - m2), and Var(g) = E[IF^2] / n.
    const int n = (int)v.size();
    skewness = stderrSkewness = 0;
    double mean = 0;
    for (double x : v)
        mean += x;
    mean /= n;
    double m2 = 0, m3 = 0;
    for (double x : v)
    {
        const double d = x - mean;
        m2 += d * d;
        m3 += d * d * d;
    }
    m2 /= n;
    m3 /= n;
    if (m2 > 0)
    {
        const double s3 = std::pow(m2, 1.5), s5 = std::pow(m2, 2.5);  // out of the loop: pow was 5% of point sampling
        skewness = m3 / s3;
        double sif = 0;
        for (double x : v)
        {
            const double d = x - mean;
            const double inf = (d * d * d - m3 - 3 * m2 * d) / s3 - 1.5 * m3 / s5 * (d * d - m2);
            sif += inf * inf;
        }
        stderrSkewness = std::sqrt(sif / n / n);
    }
}

void histogram(const std::vector<double>& v, int bins, Mat& counts, Mat& edges)
{
    const double lo = v.front(), width = std::max(v.back() - v.front(), std::numeric_limits<double>::min());
    counts = Mat::zeros(1, bins, CV_32S);
    edges.create(1, bins + 1, CV_64F);
    for (int b = 0; b <= bins; ++b)
        edges.at<double>(b) = lo + width * b / bins;
    edges.at<double>(bins) = v.back();
    for (double x : v)
        ++counts.at<int>(std::min(bins - 1, (int)((x - lo) / width * bins)));
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv
