// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "precomp.hpp"
#include "monte_carlo_statistics.hpp"

#include <boost/math/distributions/chi_squared.hpp>

namespace cv {
namespace stereo_uncertainty {
namespace detail {

void sortTails(std::vector<double>& v, size_t k)
{
    const size_t n = v.size();
    if (2 * (k + 1) >= n)
    {
        std::sort(v.begin(), v.end());
        return;
    }
    // nth_element puts rank k at its place with the smaller values before it (unordered): O(n), then only
    // the k + 1 values of each tail are sorted.
    std::nth_element(v.begin(), v.begin() + k, v.end());
    std::sort(v.begin(), v.begin() + k);
    std::nth_element(v.begin() + k + 1, v.end() - 1 - k, v.end());
    std::sort(v.end() - k, v.end());
}

//! Good values of column c (all rows when ok is empty), in sample order.
static std::vector<double> goodColumn(const Mat& Y, const std::vector<uchar>& ok, int c)
{
    std::vector<double> v;
    v.reserve(Y.rows);
    for (int i = 0; i < Y.rows; ++i)
        if (ok.empty() || ok[i])
            v.push_back(Y.ptr<double>(i)[c]);
    return v;
}

static void selectCentralQuantiles(std::vector<double>& v, double probability);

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

/** The order statistics of ranks a .. b of each cluster into v[a .. b], sorted, when a pre-estimate brackets them
(Floyd and Rivest's selection): from a spread subsample of m values, sorted, bounds L <= H whose ranks in v are
about a - delta and b + delta (delta: 4 binomial standard deviations of a subsample rank, in v's ranks); one pass
counts the values below L and gathers those in [L, H], and where that count is at most a and the gathered values
reach past b, the cluster's ranks are exactly those of the gathered values, selected and sorted among a few
thousand values instead of all n. False (v unchanged) when a cluster is not bracketed: a skewed or clustered
sample; the caller selects in v itself. The branches of the pass are predictable (most values lie outside the
band), where std::nth_element's over all n are not: it was the slowest part of the statistics. */
static bool selectClustersInBands(std::vector<double>& v, const std::vector<std::pair<size_t, size_t>>& clusters)
{
    const size_t n = v.size(), m = 2048;
    std::vector<double> sub(m);
    for (size_t i = 0; i < m; ++i)
        sub[i] = v[i * n / m];
    std::sort(sub.begin(), sub.end());
    std::vector<std::vector<double>> bands(clusters.size());
    std::vector<size_t> below(clusters.size());
    for (size_t c = 0; c < clusters.size(); ++c)
    {
        const size_t a = clusters[c].first, b = clusters[c].second;
        const double qa = (double)a / n, qb = (double)b / n;
        const double da = 4 * std::sqrt(m * qa * (1 - qa)) + 2, db = 4 * std::sqrt(m * qb * (1 - qb)) + 2;
        const double ia = std::floor(qa * m - da), ib = std::ceil(qb * m + db);
        const double L = ia < 0 ? -std::numeric_limits<double>::infinity() : sub[(size_t)ia];
        const double H = ib >= m ? std::numeric_limits<double>::infinity() : sub[(size_t)ib];
        std::vector<double>& band = bands[c];
        band.reserve((size_t)((ib - ia + 2) * n / m) + 64);
        size_t cnt = 0;
        for (const double x : v)
        {
            if (x < L)
                ++cnt;
            else if (x <= H)
                band.push_back(x);
        }
        if (!(cnt <= a && cnt + band.size() > b))
            return false;
        below[c] = cnt;
    }
    for (size_t c = 0; c < clusters.size(); ++c)
    {
        std::vector<double>& band = bands[c];
        const size_t a = clusters[c].first - below[c], b = clusters[c].second - below[c];
        std::nth_element(band.begin(), band.begin() + a, band.end());
        if (b > a)
        {
            std::nth_element(band.begin() + a + 1, band.begin() + b, band.end());
            std::sort(band.begin() + a + 1, band.begin() + b);
        }
        std::copy(band.begin() + a, band.begin() + b + 1, v.begin() + clusters[c].first);
    }
    return true;
}

/** Reorders v so that every order statistic quantileSorted() reads for the central-interval quantiles
(1 -+ P) / 2 and quantileStdErr() reads around them is in its sorted place: the same values as after a full
sort, by selection (std::nth_element) of each cluster of ranks and a sort of the few values inside it,
about 4n comparisons instead of n log2 n (four sorts of 10^5 values were a sixth of a Monte Carlo run); from
8192 values on, in bands that a subsample brackets (selectClustersInBands()), where v's other entries are then
left unspecified (v is no longer a permutation of the values: the callers read those ranks only). */
static void selectCentralQuantiles(std::vector<double>& v, double probability)
{
    const size_t n = v.size();
    if (n < 2)
        return;
    std::vector<size_t> ranks;
    for (const double q0 : {0.5 * (1 - probability), 0.5 * (1 + probability)})
    {
        const double s = std::sqrt(q0 * (1 - q0) / n);
        for (const double q : {q0 - s, q0, q0 + s})
        {
            const double h = (n - 1) * std::min(1.0, std::max(0.0, q));  // as quantileSorted()
            const size_t lo = (size_t)std::floor(h);
            ranks.push_back(lo);
            ranks.push_back(std::min(lo + 1, n - 1));
        }
    }
    std::sort(ranks.begin(), ranks.end());
    // Clusters: ranks a .. b with no gap wider than the values a sort of the range would cost to select (at most
    // n / 16: for a few thousand samples the two tails are 0.95 n apart, cheaper to select apart); disjoint.
    std::vector<std::pair<size_t, size_t>> clusters;
    for (size_t i = 0; i < ranks.size();)
    {
        size_t j = i;
        while (j + 1 < ranks.size() && ranks[j + 1] - ranks[j] <= std::min<size_t>(4096, n / 16))
            ++j;
        const size_t a = clusters.empty() ? ranks[i] : std::max(ranks[i], clusters.back().second + 1);
        if (a <= ranks[j])
            clusters.emplace_back(a, ranks[j]);
        i = j + 1;
    }
    if (n >= 8192 && selectClustersInBands(v, clusters))
        return;
    size_t done = 0;  // v[0, done) holds its final values
    for (const auto& cl : clusters)
    {
        const size_t a = cl.first, b = cl.second;
        std::nth_element(v.begin() + done, v.begin() + a, v.end());
        if (b > a)
        {
            std::nth_element(v.begin() + a + 1, v.begin() + b, v.end());
            std::sort(v.begin() + a + 1, v.begin() + b);
        }
        done = b + 1;
    }
}

/** The chi2(d) distribution function: for d <= 8 in closed form in double precision (P(d/2, x/2) by the
recurrence of the regularized gamma function from erf or 1 - e^-y, to a few ulps of 1), otherwise Boost's.
Boost's long-double evaluation was a quarter of a 10^5-sample Monte Carlo run (the Kolmogorov-Smirnov check
evaluates it once per sample). */
static double chiSquaredCdf(double x, int d)
{
    if (!(x > 0))
        return 0;
    if (d > 8)
        return boost::math::cdf(boost::math::chi_squared_distribution<double>((double)d), x);
    const double y = 0.5 * x, e = std::exp(-y);
    double P, term;  // P(a, y) and y^a e^-y / Gamma(a + 1) for the current a
    int a2;          // 2a
    if (d % 2 == 0)
    {
        P = -std::expm1(-y);  // P(1, y)
        term = y * e;         // y e^-y / Gamma(2)
        a2 = 2;
    }
    else
    {
        P = std::erf(std::sqrt(y));                          // P(1/2, y)
        term = std::sqrt(y) * e / (0.5 * std::sqrt(CV_PI));  // y^(1/2) e^-y / Gamma(3/2)
        a2 = 1;
    }
    for (; a2 < d; a2 += 2)
    {
        P -= term;  // P(a + 1, y) = P(a, y) - y^a e^-y / Gamma(a + 1)
        term *= y / (0.5 * a2 + 1);  // y^(a+1) e^-y / Gamma(a + 2)
    }
    return std::min(1.0, std::max(0.0, P));
}

Mat monteCarloFigures(const Mat& Y, const std::vector<uchar>& ok, double probability)
{
    const int d = Y.cols;
    Mat f(1, 4 * d, CV_64F, Scalar(std::numeric_limits<double>::quiet_NaN()));
    for (int c = 0; c < d; ++c)
    {
        std::vector<double> v = goodColumn(Y, ok, c);
        if (v.size() < 2)
            continue;
        double sum = 0, sq = 0;  // in sample order
        for (double x : v)
            sum += x;
        const double mean = sum / v.size();
        for (double x : v)
            sq += (x - mean) * (x - mean);
        selectCentralQuantiles(v, probability);  // the two quantiles below read only those ranks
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

/** The good rows of the blocks (compacted) as one sequence: row k of all blocks, in sample order, whatever the
split into blocks (one in the fixed mode, one per batch in the adaptive one), so that both give the same sums. */
class GoodRows
{
public:
    explicit GoodRows(const std::vector<Mat>& blocks) : blocks_(blocks), start_(blocks.size() + 1, 0)
    {
        for (size_t b = 0; b < blocks.size(); ++b)
            start_[b + 1] = start_[b] + blocks[b].rows;
    }
    int size() const { return start_.back(); }
    //! f(y, k) for the rows k = begin .. end-1, in order.
    template <typename F>
    void forEach(int begin, int end, F f) const
    {
        size_t b = std::upper_bound(start_.begin(), start_.end(), begin) - start_.begin() - 1;
        for (int k = begin; k < end; ++b)
        {
            const Mat& Y = blocks_[b];
            for (const int stop = std::min(end, start_[b + 1]); k < stop; ++k)
                f(Y.ptr<double>(k - start_[b]), k);
        }
    }

private:
    const std::vector<Mat>& blocks_;
    std::vector<int> start_;  // start_[b]: the index of block b's first row; start_.back() = all rows
};

/** The fixed split of n samples into chunks for the parallel passes: 1024 rows (or fewer, larger chunks when the
per-chunk partial sums, `partial` doubles each, would exceed 2^21 doubles in all), a function of n and d only.
Each chunk's sums run in sample order and the chunks' sums are added in chunk order, so the results do not
depend on the number of threads. */
struct Chunks
{
    Chunks(int n_, size_t partial) : n(n_), rows(1024)
    {
        const size_t maxChunks = std::max<size_t>(1, ((size_t)1 << 21) / std::max<size_t>(1, partial));
        if ((size_t)(n + rows - 1) / rows > maxChunks)
            rows = (int)((n + maxChunks - 1) / maxChunks);
        count = (n + rows - 1) / rows;
    }
    int begin(int c) const { return c * rows; }
    int end(int c) const { return std::min(n, (c + 1) * rows); }
    //! body(c) for every chunk c, in parallel.
    template <typename F>
    void forEach(F body) const
    {
        parallel_for_(Range(0, count), [&](const Range& r) {
            for (int c = r.start; c < r.end; ++c)
                body(c);
        });
    }
    int n, rows, count;
};

/** f(e, k) for the deviation e = y - mu of every row k = begin .. end-1. D: d fixed at compile time (3, one point:
f's loops unrolled, e in registers), or 0 for d = dRuntime. */
template <int D, typename F>
static void forEachDeviation(const GoodRows& rows, int begin, int end, int dRuntime, const double* mu, F f)
{
    const int d = D > 0 ? D : dRuntime;
    AutoBuffer<double, 16> buf(d);
    double* e = buf.data();
    rows.forEach(begin, end, [&](const double* y, int k) {
        for (int c = 0; c < d; ++c)
            e[c] = y[c] - mu[c];
        f(e, k);
    });
}

/** The second pass over rows begin .. end-1: sum e e^T into the lower triangle of C (d x d row-major, zeroed) and
e_a^4 into m4, in sample order. */
template <int D>
static void centralSums(const GoodRows& rows, int begin, int end, int dRuntime, const double* mu, double* C,
                        double* m4)
{
    const int d = D > 0 ? D : dRuntime;
    forEachDeviation<D>(rows, begin, end, d, mu, [&](const double* e, int) {
        for (int a = 0; a < d; ++a)
        {
            double* row = C + a * d;
            for (int b = 0; b <= a; ++b)
                row[b] += e[a] * e[b];
            m4[a] += e[a] * e[a] * e[a] * e[a];
        }
    });
}

/** The squared Mahalanobis distance e^T Cinv e (Cinv d x d row-major) of each row k = begin .. end-1: f(k, q). */
template <int D, typename F>
static void mahalanobisSquares(const GoodRows& rows, int begin, int end, int dRuntime, const double* mu,
                               const double* Cinv, F f)
{
    const int d = D > 0 ? D : dRuntime;
    forEachDeviation<D>(rows, begin, end, d, mu, [&](const double* e, int k) {
        double q = 0;
        for (int a = 0; a < d; ++a)
        {
            const double* row = Cinv + a * d;
            double t = 0;
            for (int b = 0; b < d; ++b)
                t += row[b] * e[b];
            q += e[a] * t;
        }
        f(k, q);
    });
}

/** The Kolmogorov-Smirnov distance of the n squared Mahalanobis distances Q (in sample order) from chi2(d): the max
over the sorted Q_(k) of (k+1)/n - F_k and F_k - k/n, F_k = chiSquaredCdf(Q_(k), d). In parallel, with no
dependence on the threads (the sorted values are unique, and so is a max):
- Sort: each chunk's values are counted into kParts parts of [0, qmax] (the part of q is that of F at the knot
  below q, of 1024 equally spaced knots: monotonic in q, about n / kParts values a part), moved to their part in
  `sorted`, and each part is bucket-sorted by itself (as many buckets as values over the part's range: linear
  time).
- F only where the maximum can be: F is evaluated at both ends of every run of kRun ranks (their terms are
  members of the max: a lower bound Dlow), and inside a run only when its bound, (last+1)/n - F_first and
  F_last - first/n (F increases with q), reaches Dlow - 1e-12 (the margin covers F's rounding): a run below it
  holds no maximum. F (exp and erf per value) was a third of the statistics' work; most runs are skipped. */
static double ksDistanceChiSquared(const double* Q, double qmax, int d, const Chunks& chunks)
{
    const int n = chunks.n, kParts = 256, kKnots = 1024, kRun = 16;
    const double h = qmax > 0 && std::isfinite(qmax) ? qmax / kKnots : 1.0, invh = 1.0 / h;
    std::vector<int> knotPart(kKnots);
    for (int j = 0, prev = 0; j < kKnots; ++j)  // made non-decreasing: F's rounding cannot break the order
        knotPart[j] = prev = std::max(prev, std::min(kParts - 1, (int)(chiSquaredCdf(j * h, d) * kParts)));
    const auto part = [&](double q) {
        return knotPart[(size_t)std::min<double>(kKnots - 1, std::max(0.0, q) * invh)];
    };
    std::vector<uint32_t> next((size_t)chunks.count * kParts, 0);  // counts, then each chunk's next place per part
    chunks.forEach([&](int c) {
        uint32_t* counts = &next[(size_t)c * kParts];
        for (int k = chunks.begin(c); k < chunks.end(c); ++k)
            ++counts[part(Q[k])];
    });
    std::vector<uint32_t> partStart(kParts + 1);
    uint32_t pos = 0;  // the parts in order, in each the chunks in order
    for (int p = 0; p < kParts; ++p)
    {
        partStart[p] = pos;
        for (int c = 0; c < chunks.count; ++c)
        {
            uint32_t& slot = next[(size_t)c * kParts + p];
            const uint32_t count = slot;
            slot = pos;
            pos += count;
        }
    }
    partStart[kParts] = pos;
    CV_Assert(pos == (uint32_t)n);
    // Run r of part p is the r-th kRun ranks of the part; runStart[p]: the index of its first run in all parts.
    std::vector<uint32_t> runStart(kParts + 1, 0);
    for (int p = 0; p < kParts; ++p)
        runStart[p + 1] = runStart[p] + (partStart[p + 1] - partStart[p] + kRun - 1) / kRun;
    // The buffers are few and reused (Q and the partitioned values, each part sorted in a buffer of its own size
    // and copied back): fresh pages cost a fault each (~10 us on this VM), and a large free at the end of the call
    // is given back to the system, so every call would fault its buffers in again.
    std::vector<double> sorted(n), runF(2 * (size_t)runStart[kParts]);  // sorted: the values partitioned by part
    chunks.forEach([&](int c) {
        uint32_t* at = &next[(size_t)c * kParts];
        for (int k = chunks.begin(c); k < chunks.end(c); ++k)
            sorted[at[part(Q[k])]++] = Q[k];
    });
    const auto term = [n](double k, double F) { return std::max((k + 1.0) / n - F, F - k / n); };
    // Per part: sort, then F at both ends of its runs (into runF) and Dlow.
    std::vector<double> partMax(kParts, 0.0);
    parallel_for_(Range(0, kParts), [&](const Range& r) {
        std::vector<uint32_t> end;
        std::vector<double> out;
        for (int p = r.start; p < r.end; ++p)
        {
            const uint32_t first = partStart[p], m = partStart[p + 1] - first;
            if (m == 0)
                continue;
            double* in = sorted.data() + first;
            out.resize(m);
            const auto range = std::minmax_element(in, in + m);
            const double lo = *range.first, scale = *range.second > lo ? m / (*range.second - lo) : 0.0;
            // The bucket of x, monotonic in x. One array: the counts, their prefix sums (each bucket's start), then,
            // as the values are placed, each bucket's end.
            const auto bucket = [m, lo, scale](double x) { return (uint32_t)std::min<double>(m - 1, (x - lo) * scale); };
            end.assign(m + 1, 0);
            for (uint32_t i = 0; i < m; ++i)
                ++end[bucket(in[i]) + 1];
            for (uint32_t b = 0; b < m; ++b)
                end[b + 1] += end[b];
            for (uint32_t i = 0; i < m; ++i)
                out[end[bucket(in[i])]++] = in[i];
            for (uint32_t b = 0, begin = 0; b < m; begin = end[b++])  // bucket b: [end[b - 1], end[b])
                if (end[b] - begin > 1)
                    std::sort(out.begin() + begin, out.begin() + end[b]);
            std::copy(out.begin(), out.begin() + m, in);
            double D = 0;
            double* F = &runF[2 * (size_t)runStart[p]];
            for (uint32_t i = 0; i < m; i += kRun, F += 2)
            {
                const uint32_t j = std::min(i + kRun, m) - 1;
                F[0] = chiSquaredCdf(in[i], d);
                F[1] = chiSquaredCdf(in[j], d);
                D = std::max(D, std::max(term(first + i, F[0]), term(first + j, F[1])));
            }
            partMax[p] = D;
        }
    });
    const double Dlow = *std::max_element(partMax.begin(), partMax.end());
    // Inside the runs whose bound reaches Dlow.
    parallel_for_(Range(0, kParts), [&](const Range& r) {
        for (int p = r.start; p < r.end; ++p)
        {
            const uint32_t first = partStart[p], m = partStart[p + 1] - first;
            const double* q = sorted.data() + first;
            const double* F = &runF[2 * (size_t)runStart[p]];
            double D = 0;
            for (uint32_t i = 0; i < m; i += kRun, F += 2)
            {
                const uint32_t j = std::min(i + kRun, m) - 1;
                const double bound = std::max((first + j + 1.0) / n - F[0], F[1] - (double)(first + i) / n);
                if (!(bound + 1e-12 < Dlow))
                    for (uint32_t k = i + 1; k < j; ++k)
                        D = std::max(D, term(first + k, chiSquaredCdf(q[k], d)));
            }
            partMax[p] = D;
        }
    });
    return std::max(Dlow, *std::max_element(partMax.begin(), partMax.end()));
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
    const GoodRows rows(blocks);
    // Two passes over the samples (the mean, then the central sums), each in fixed chunks summed in parallel and
    // added in chunk order: deterministic for a given seed, whatever the number of threads.
    const size_t dd = (size_t)d * d;
    const Chunks chunks(n, dd + d);
    std::vector<double> partial((size_t)chunks.count * (dd + d), 0.0);
    chunks.forEach([&](int c) {
        double* s = &partial[(size_t)c * d];
        rows.forEach(chunks.begin(c), chunks.end(c), [&](const double* y, int) {
            for (int a = 0; a < d; ++a)
                s[a] += y[a];
        });
    });
    Mat mean = Mat::zeros(1, d, CV_64F);
    double* mu = mean.ptr<double>();
    for (int c = 0; c < chunks.count; ++c)
        for (int a = 0; a < d; ++a)
            mu[a] += partial[(size_t)c * d + a];
    for (int a = 0; a < d; ++a)
        mu[a] /= n;
    std::fill(partial.begin(), partial.end(), 0.0);
    chunks.forEach([&](int c) {
        double *C = &partial[(size_t)c * (dd + d)], *m4 = C + dd;
        if (d == 3)
            centralSums<3>(rows, chunks.begin(c), chunks.end(c), d, mu, C, m4);
        else
            centralSums<0>(rows, chunks.begin(c), chunks.end(c), d, mu, C, m4);
    });
    Mat C = Mat::zeros(d, d, CV_64F), m4 = Mat::zeros(1, d, CV_64F);
    double *Cs = C.ptr<double>(), *m4s = m4.ptr<double>();
    for (int c = 0; c < chunks.count; ++c)
    {
        const double* s = &partial[(size_t)c * (dd + d)];
        for (int a = 0; a < d; ++a)
        {
            for (int b = 0; b <= a; ++b)
                Cs[a * d + b] += s[a * d + b];
            m4s[a] += s[dd + a];
        }
    }
    for (int a = 0; a < d; ++a)  // e_a e_b = e_b e_a: the same sums as the full square
        for (int b = 0; b < a; ++b)
            Cs[b * d + a] = Cs[a * d + b];
    std::vector<double>().swap(partial);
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
    }
    // The percentile bounds: the columns in parallel, each selected in a buffer of its own (one per stripe). Order
    // statistics are exact: no dependence on the threads.
    parallel_for_(Range(0, d), [&](const Range& r) {
        std::vector<double> v(n);
        for (int c = r.start; c < r.end; ++c)
        {
            rows.forEach(0, n, [&](const double* y, int k) { v[k] = y[c]; });
            selectCentralQuantiles(v, probability);  // quantileSorted() and quantileStdErr() below read only those
            mc.lower.at<double>(c) = quantileSorted(v, qlo);
            mc.upper.at<double>(c) = quantileSorted(v, qhi);
            mc.stderrLower.at<double>(c) = quantileStdErr(v, qlo);
            mc.stderrUpper.at<double>(c) = quantileStdErr(v, qhi);
        }
    }, std::min(d, std::max(1, getNumThreads())));
    // Squared Mahalanobis distances against chi2(d): the Kolmogorov-Smirnov distance.
    Mat Cinv;
    if (mahalanobisTest && invert(C, Cinv, DECOMP_CHOLESKY) != 0)
    {
        // Per sample, in parallel: the distance (into the matrix of distances the caller keeps, else a buffer).
        Mat d2(n, 1, CV_64F);
        double* q = d2.ptr<double>();
        CV_Assert(Cinv.isContinuous());
        const double* Ci = Cinv.ptr<double>();
        std::vector<double> chunkMax(chunks.count, 0.0);
        chunks.forEach([&](int c) {
            double& qmax = chunkMax[c];
            const auto put = [&](int k, double q2) {
                q[k] = q2;
                qmax = std::max(qmax, q2);
            };
            if (d == 3)
                mahalanobisSquares<3>(rows, chunks.begin(c), chunks.end(c), d, mu, Ci, put);
            else
                mahalanobisSquares<0>(rows, chunks.begin(c), chunks.end(c), d, mu, Ci, put);
        });
        mc.ksStatistic = ksDistanceChiSquared(q, *std::max_element(chunkMax.begin(), chunkMax.end()), d, chunks);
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

void shortestCoverageInterval(std::vector<double>& v, double probability, Interval& interval,
                              double& stderrLower, double& stderrUpper)
{
    const int n = (int)v.size();
    // GUM S1 7.7.2: q = int(P n + 1/2) samples apart; the shortest of [y_(i), y_(i+q)].
    int q = (int)std::floor(probability * n + 0.5);
    q = std::min(std::max(q, 1), n - 1);
    // Ranks 0 .. n-1-q and q .. n-1, and the standard errors' (at most (n-1) sqrt(1/(4n)) + 1 beyond).
    sortTails(v, (size_t)(n - 1 - q) + (size_t)std::ceil(0.5 * std::sqrt((double)n)) + 2);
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
    const auto range = std::minmax_element(v.begin(), v.end());
    const double lo = *range.first, hi = *range.second, width = std::max(hi - lo, std::numeric_limits<double>::min());
    counts = Mat::zeros(1, bins, CV_32S);
    edges.create(1, bins + 1, CV_64F);
    for (int b = 0; b <= bins; ++b)
        edges.at<double>(b) = lo + width * b / bins;
    edges.at<double>(bins) = hi;
    for (double x : v)
        ++counts.at<int>(std::min(bins - 1, (int)((x - lo) / width * bins)));
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv
