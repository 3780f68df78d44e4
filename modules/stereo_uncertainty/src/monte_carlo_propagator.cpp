// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Monte Carlo simulation, the reference method (MonteCarloPropagator in propagation.hpp): the sampler (one
// cv::RNG per block of samples, thread-count independent), the fixed and the adaptive (GUM S1 7.9) modes; the
// statistics of the samples are in monte_carlo_statistics.cpp.
#include "precomp.hpp"
#include "monte_carlo_statistics.hpp"
#include "point_set_problem.hpp"

namespace cv {
namespace stereo_uncertainty {

namespace {

using detail::PointSetProblem;

/** Draws Monte Carlo samples of a PointSetProblem. Sample s uses the random stream of block s / blockSize
(a cv::RNG seeded from the seed and the block index) at position s % blockSize, so its value depends on
(seed, s) only: any split of the work over threads or batches gives the same samples. */
class MonteCarloSampler
{
public:
    MonteCarloSampler(const PointSetProblem& problem, uint64 seed, int blockSize, bool linearStart);
    //! Samples first .. first+count-1 mapped through g: Y (count x q) and ok (count flags), in parallel.
    void draw(int first, int count, const PointFunction& g, Mat& Y, std::vector<uchar>& ok) const;

private:
    const PointSetProblem& prob_;
    uint64 seed_;
    int blockSize_;
    PointSetProblem::LinearStart start_;  // empty unless Params::linearStart applies
};

/** out = mean + L x for a square n x n L (raw buffers: this runs once per Monte Carlo sample). L is the Cholesky
factor in the usual case (lower triangular; diagonal for independent coordinates) but may be full (the eigen
fallback of squareRoot), so each row runs over the columns from its first to its last non-zero entry, which
the constructor finds once: a term l_ij x_j with l_ij = 0 adds a zero, which leaves the sum as it is, so this
is the full product's result (a 4 x 4 product was a third of the sampler's own work per sample). A diagonal L
(every row's span its own column: independent pixel noise) takes a loop of its own, mean_i + l_ii x_i, the
same operations as the general loop's one term. */
class Affine
{
public:
    Affine(const double* mean, const Mat& L)
        : mean_(mean), l_(L.empty() ? 0 : L.ptr<double>()), stride_(L.empty() ? 0 : L.step1()), n_(L.rows),
          span_(2 * L.rows), diag_(L.rows), diagonal_(true)
    {
        for (int i = 0; i < n_; ++i)
        {
            const double* l = l_ + i * stride_;
            int lo = 0, hi = L.cols;
            while (lo < hi && l[lo] == 0)
                ++lo;
            while (hi > lo && l[hi - 1] == 0)
                --hi;
            span_[2 * i] = lo;
            span_[2 * i + 1] = hi;
            diagonal_ = diagonal_ && lo == i && hi == i + 1;
            diag_[i] = l[i];
        }
    }
    void operator()(const double* x, double* out) const
    {
        if (diagonal_)
        {
            const double *m = mean_, *l = diag_.data();
            for (int i = 0, n = n_; i < n; ++i)
                out[i] = m[i] + l[i] * x[i];
            return;
        }
        for (int i = 0; i < n_; ++i)
        {
            const double* l = l_ + i * stride_;
            double acc = mean_[i];
            for (int j = span_[2 * i]; j < span_[2 * i + 1]; ++j)
                acc += l[j] * x[j];
            out[i] = acc;
        }
    }

private:
    const double* mean_;
    const double* l_;  // row i at l_ + i stride_
    size_t stride_;
    int n_;
    AutoBuffer<int, 32> span_;
    AutoBuffer<double, 16> diag_;  // l_ii
    bool diagonal_;
};

/** The standard normal draws of one block's cv::RNG, in order: RNG::fill(NORMAL, 0, 1) of a float buffer at a time
gives the very values of successive RNG::gaussian(1.0) calls (both are OpenCV's float ziggurat on the same state,
and the fill's scaling by 1 and shift by 0 is exact), without a library call per draw (a quarter of a draw's
cost). Draws ahead of the block's last sample are never used: the generator is the block's own. */
class NormalStream
{
public:
    explicit NormalStream(uint64 state) : rng_(state) {}
    //! The next m draws into x, the buffer refilled whenever it runs out (as one draw at a time would).
    void next(int m, double* x)
    {
        while (m > 0)
        {
            if (pos_ == kChunk)
            {
                Mat chunk(1, kChunk, CV_32F, buf_);
                rng_.fill(chunk, RNG::NORMAL, 0.0, 1.0);
                pos_ = 0;
            }
            const int t = std::min(m, kChunk - pos_);
            for (int a = 0; a < t; ++a)
                x[a] = buf_[pos_ + a];
            pos_ += t;
            x += t;
            m -= t;
        }
    }

private:
    static const int kChunk = 1024;
    RNG rng_;
    float buf_[kChunk];
    int pos_ = kChunk;
};

//! SplitMix64: well-separated states for the per-block generators from (seed, block).
uint64 mixSeed(uint64 seed, uint64 block)
{
    uint64 z = seed + 0x9E3779B97F4A7C15ULL * (block + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return z ? z : 0x2545F4914F6CDD1DULL;  // cv::RNG treats 0 as "default state"
}

MonteCarloSampler::MonteCarloSampler(const PointSetProblem& problem, uint64 seed, int blockSize, bool linearStart)
    : prob_(problem), seed_(seed), blockSize_(blockSize), start_(problem, linearStart)
{
    // OpenCV 4.6 fills RNG::gaussian's ziggurat tables lazily in unsynchronized statics: fill them here, on one
    // thread, before the blocks draw in parallel.
    RNG(1).gaussian(1.0);
}

void MonteCarloSampler::draw(int first, int count, const PointFunction& g, Mat& Y, std::vector<uchar>& ok) const
{
    const int d = 3 * prob_.numPoints();
    Y.create(count, g.dims(), CV_64F);
    ok.assign(count, 0);
    if (count <= 0)
        return;
    const int firstBlock = first / blockSize_, lastBlock = (first + count - 1) / blockSize_;
    const Mat& Lp = prob_.sqrtCovP();
    const Mat& Lk = prob_.sqrtCovKActive();
    const int mp = Lp.rows, mk = Lk.rows;
    const double *meanP = prob_.meanP().ptr<double>(), *meanK = mk > 0 ? prob_.meanKActive().ptr<double>() : 0;
    const Affine toP(meanP, Lp), toK(meanK, Lk);
    parallel_for_(Range(firstBlock, lastBlock + 1), [&](const Range& r) {
        // Per thread: the standard normal draws and the sample (p, k) in stack buffers, one model for drawn calibrations.
        AutoBuffer<double, 64> buf(2 * (mp + mk));
        double *xp = buf.data(), *xk = xp + mp, *p = xk + mk, *k = p + mp;
        PointSetProblem::CalibrationSample calibration(prob_);
        AutoBuffer<double, 48> y(d);
        for (int b = r.start; b < r.end; ++b)
        {
            NormalStream rng(mixSeed(seed_, (uint64)b));
            for (int i = 0; i < blockSize_; ++i)
            {
                const int s = b * blockSize_ + i;
                if (s >= first + count)
                    break;
                // Always draw, so that sample s has the same value whatever range is requested (xk follows xp).
                rng.next(mp + mk, xp);
                if (s < first)
                    continue;
                toP(xp, p);
                if (mk > 0)
                    toK(xk, k);
                ok[s - first] = prob_.evaluate(p, k, y.data(), calibration, &start_) == STATUS_OK &&
                                g.value(y.data(), Y.ptr<double>(s - first)) == STATUS_OK;
            }
        }
    });
}

const int kMonteCarloBlock = 1024;

void checkMonteCarloParams(const MonteCarloPropagator::Params& p)
{
    if (p.numSamples < 2)
        CV_Error(Error::StsOutOfRange, format("params.numSamples must be >= 2, got %d", p.numSamples));
    if (!(p.probability > 0 && p.probability < 1))
        CV_Error(Error::StsOutOfRange, format("params.probability must be in (0, 1), got %g", p.probability));
    if (!(p.tolerance >= 0 && std::isfinite(p.tolerance)))
        CV_Error(Error::StsOutOfRange, format("params.tolerance must be >= 0 and finite, got %g", p.tolerance));
    if (p.tolerance > 0 && p.batchSize < 100)
        CV_Error(Error::StsOutOfRange, format("params.batchSize must be >= 100 in the adaptive mode, got %d", p.batchSize));
    if (p.tolerance > 0 && p.maxSamples < 2 * p.batchSize)
        CV_Error(Error::StsOutOfRange, format("params.maxSamples must be >= 2 batchSize in the adaptive mode, got %d",
                                              p.maxSamples));
}

class MonteCarloPropagatorImpl CV_FINAL : public MonteCarloPropagator
{
public:
    explicit MonteCarloPropagatorImpl(const Params& p) : params_(p) {}
    int method() const CV_OVERRIDE { return METHOD_MONTE_CARLO; }
    Params getParams() const CV_OVERRIDE { return params_; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.MonteCarloPropagator"; }

    FunctionUncertainty propagateFunction(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                          const InputErrors& errors, const PointFunction& g,
                                          const PropagationOptions& options) const CV_OVERRIDE
    {
        detail::checkPropagationOptions(options);
        // The caller's requests for this call; params_ is never changed.
        const double probability = options.probability > 0 ? options.probability : params_.probability;
        const bool keepSamples = options.keepSamples || params_.keepSamples;
        return detail::propagateFunctionWith(METHOD_MONTE_CARLO, triangulator, imagePoints, errors,
                                             [&](const detail::PointSetProblem& prob, FunctionUncertainty& u) {
                                                 estimate(prob, g, probability, keepSamples, u);
                                             });
    }

private:
    void estimate(const detail::PointSetProblem& prob, const PointFunction& g, double probability, bool keepSamples,
                  FunctionUncertainty& e) const
    {
        MonteCarloSampler sampler(prob, (uint64)params_.seed, kMonteCarloBlock, params_.linearStart);
        std::vector<Mat> Y;     // the drawn samples of g: one block, or one per batch (never concatenated)
        std::vector<uchar> ok;  // per sample
        if (params_.tolerance > 0)
        {
            // GUM S1 7.9: batches until 2 s / sqrt(h) <= delta for every figure of the batch results.
            std::vector<Mat> batchFigures;
            for (int drawn = 0; drawn + params_.batchSize <= params_.maxSamples;)
            {
                Mat Yb;
                std::vector<uchar> okb;
                sampler.draw(drawn, params_.batchSize, g, Yb, okb);
                drawn += params_.batchSize;
                batchFigures.push_back(detail::monteCarloFigures(Yb, okb, probability));
                Y.push_back(Yb);
                ok.insert(ok.end(), okb.begin(), okb.end());
                if (batchFigures.size() >= 2 && detail::batchesConverged(batchFigures, params_.tolerance))
                    break;
            }
        }
        else
        {
            Y.resize(1);
            sampler.draw(0, params_.numSamples, g, Y[0], ok);
        }
        e.status = detail::summarizeMonteCarlo(Y, ok, probability, keepSamples, e.mean, e.covariance, e.monteCarlo);
    }

    Params params_;
};

}  // namespace

int detail::monteCarloRowSeed(int seed, int row)
{
    return row == 0 ? seed : (int)(mixSeed((uint64)(int64)seed, (uint64)row + 0x5D588B656C078965ULL) >> 33);
}

Ptr<MonteCarloPropagator> MonteCarloPropagator::create(const MonteCarloPropagator::Params& params)
{
    checkMonteCarloParams(params);
    return makePtr<MonteCarloPropagatorImpl>(params);
}

}  // namespace stereo_uncertainty
}  // namespace cv
