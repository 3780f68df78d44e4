// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "propagation_problem.hpp"
#include "triangulation_problem.hpp"

#include <boost/math/distributions/chi_squared.hpp>

namespace cv {
namespace stereo_uncertainty {
namespace detail {

// ---- inputs -------------------------------------------------------------------------------------------

//! Sigma_p of M stacked points from the per-point forms (block-diagonal) or a full 2NM x 2NM matrix.
static Mat stackedImagePointCov(const Mat& cov, int N, int M)
{
    const int n = 2 * N * M;
    if (M > 1 && cov.rows == n && cov.cols == n)
        return checkCovariance(cov, n, "errors.imagePointCov", true);
    const Mat block = expandImagePointCov(cov, N, "errors.imagePointCov");
    Mat full = Mat::zeros(n, n, CV_64F);
    for (int j = 0; j < M; ++j)
        block.copyTo(full(Rect(2 * N * j, 2 * N * j, 2 * N, 2 * N)));
    return full;
}

static Mat stackedImagePointBias(const Mat& bias, int N, int M)
{
    const int n = 2 * N * M;
    if (bias.empty())
        return Mat::zeros(n, 1, CV_64F);
    const Mat b = toColumnVector(bias, "errors.imagePointBias");
    if (b.rows != 2 * N && b.rows != n)
        CV_Error(Error::StsBadSize, format("errors.imagePointBias must have %d (per point) or %d values, got %d", 2 * N, n, b.rows));
    for (int i = 0; i < b.rows; ++i)
        if (!std::isfinite(b.at<double>(i)))
            CV_Error(Error::StsBadArg, format("errors.imagePointBias must be finite, entry %d is %g", i, b.at<double>(i)));
    return b.rows == n ? b : repeat(b, M, 1);
}

void PointSetProblem::validate(const Triangulator& tri, int numPoints, const InputErrors& errors)
{
    const int N = tri.getModel()->numViews(), np = tri.getModel()->numParams();
    stackedImagePointCov(errors.imagePointCov, N, numPoints);
    stackedImagePointBias(errors.imagePointBias, N, numPoints);
    if (!errors.paramCov.empty())
        checkCovariance(errors.paramCov, np, "errors.paramCov", false);
    if (!errors.paramBias.empty())
    {
        const Mat b = toColumnVector(errors.paramBias, "errors.paramBias");
        if (b.rows != np)
            CV_Error(Error::StsBadSize, format("errors.paramBias must have numParams() = %d values, got %d", np, b.rows));
        for (int i = 0; i < np; ++i)
            if (!std::isfinite(b.at<double>(i)))
                CV_Error(Error::StsBadArg, format("errors.paramBias must be finite, entry %d is %g", i, b.at<double>(i)));
    }
}

PointSetProblem::PointSetProblem(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                 const InputErrors& errors, InputArray truePoints)
    : tri_(triangulator)
{
    if (!triangulator)
        CV_Error(Error::StsNullPtr, "triangulator must not be null");
    model_ = triangulator->getModel();
    N_ = model_->numViews();
    np_ = model_->numParams();
    const Mat P = toPointMatrix(imagePoints, 2 * N_, "imagePoints");
    M_ = P.rows;
    if (M_ < 1)
        CV_Error(Error::StsBadSize, "imagePoints must hold at least one point");
    for (int i = 0; i < M_; ++i)
        for (int c = 0; c < 2 * N_; ++c)
            if (!std::isfinite(P.at<double>(i, c)))
                CV_Error(Error::StsBadArg, format("imagePoints must be finite, entry (%d,%d) is %g", i, c, P.at<double>(i, c)));
    validate(*triangulator, M_, errors);
    pBar_ = P.reshape(1, 2 * N_ * M_).clone();
    covP_ = stackedImagePointCov(errors.imagePointCov, N_, M_);
    biasP_ = stackedImagePointBias(errors.imagePointBias, N_, M_);
    meanP_ = pBar_ + biasP_;
    sqrtCovP_ = squareRoot(covP_);

    Mat k0;
    model_->getParams(k0);
    biasK_ = errors.paramBias.empty() ? Mat::zeros(np_, 1, CV_64F) : toColumnVector(errors.paramBias, "errors.paramBias");
    kMean_ = k0 + biasK_;
    hasK_ = !errors.paramCov.empty() || countNonZero(biasK_ != 0) > 0;
    covK_ = errors.paramCov.empty() ? Mat::zeros(np_, np_, CV_64F)
                                    : checkCovariance(errors.paramCov, np_, "errors.paramCov", false);
    for (int i = 0; i < np_; ++i)
        if (covK_.at<double>(i, i) > 0)
            active_.push_back(i);
    const int mk = (int)active_.size();
    Mat covKActive(mk, mk, CV_64F);
    meanKActive_.create(mk, 1, CV_64F);
    for (int a = 0; a < mk; ++a)
    {
        meanKActive_.at<double>(a) = kMean_.at<double>(active_[a]);
        for (int b = 0; b < mk; ++b)
            covKActive.at<double>(a, b) = covK_.at<double>(active_[a], active_[b]);
    }
    sqrtCovK_ = mk > 0 ? squareRoot(covKActive) : Mat(0, 0, CV_64F);

    triMean_ = countNonZero(biasK_ != 0) > 0
                   ? Triangulator::create(model_->withParams(kMean_), tri_->getImagePointCov(), tri_->getParams())
                   : tri_;

    // The nominal estimate T(p-bar, k-bar): the linearization point and the start of every other solve.
    nominal_.create(M_, 3, CV_64F);
    for (int j = 0; j < M_ && status_ == STATUS_OK; ++j)
    {
        Vec3d x;
        status_ = tri_->triangulatePoint(pBar_.ptr<double>() + 2 * N_ * j, x);
        for (int a = 0; a < 3; ++a)
            nominal_.at<double>(j, a) = x[a];
    }
    if (!truePoints.empty())
    {
        reference_ = toPointMatrix(truePoints, 3, "truePoints");
        if (reference_.rows != M_)
            CV_Error(Error::StsBadSize, format("truePoints must have one row per image point row (%d), got %d", M_,
                                               reference_.rows));
    }
    else
        reference_ = nominal_;
}

PointSetUncertainty PointSetProblem::emptyResult(int method) const
{
    PointSetUncertainty u;
    u.method = method;
    u.status = status_;
    return u;
}

// ---- the algorithm T as a black box -------------------------------------------------------------------

int PointSetProblem::evaluate(const Mat& p, const Mat& kActive, double* y) const
{
    Ptr<Triangulator> tri = triMean_;
    if (!active_.empty())
    {
        Mat k = kMean_.clone();
        for (size_t a = 0; a < active_.size(); ++a)
            k.at<double>(active_[a]) = kActive.at<double>((int)a);
        try
        {
            tri = Triangulator::create(model_->withParams(k), tri_->getImagePointCov(), tri_->getParams());
        }
        catch (const cv::Exception&)
        {
            return STATUS_INVALID_INPUT;  // a drawn calibration that is not a valid model (e.g. a negative focal length)
        }
    }
    for (int j = 0; j < M_; ++j)
    {
        const Vec3d x0(nominal_.at<double>(j, 0), nominal_.at<double>(j, 1), nominal_.at<double>(j, 2));
        Vec3d x;
        const int st = tri->triangulatePoint(p.ptr<double>() + 2 * N_ * j, x, &x0);
        if (st != STATUS_OK)
            return st;
        y[3 * j] = x[0];
        y[3 * j + 1] = x[1];
        y[3 * j + 2] = x[2];
    }
    return STATUS_OK;
}

// ---- linearization ------------------------------------------------------------------------------------

//! Phi = Rx^T r at x for image points p and a model: the half-gradient of the cost. False where undefined.
static bool costGradient(const ImageFormationModel& model, int cost, const Mat& W, const double* p, const Vec3d& x,
                         Vec3d& phi)
{
    TriangulationProblem tp;
    if (tp.init(model, cost, W, p) != STATUS_OK)
        return false;
    Mat r, Rx;
    if (!tp.residual(x, r, &Rx))
        return false;
    const Mat g = Rx.t() * r;
    phi = Vec3d(g.at<double>(0), g.at<double>(1), g.at<double>(2));
    return true;
}

int PointSetProblem::linearize(Mat& A, Mat& B) const
{
    const int n2 = 2 * N_, cost = tri_->getCost();
    const Mat W = whitener(tri_->getImagePointCov());
    A = Mat::zeros(3 * M_, n2 * M_, CV_64F);
    B = hasK_ ? Mat::zeros(3 * M_, np_, CV_64F) : Mat();
    for (int j = 0; j < M_; ++j)
    {
        const double* pj = pBar_.ptr<double>() + n2 * j;
        const Vec3d x(nominal_.at<double>(j, 0), nominal_.at<double>(j, 1), nominal_.at<double>(j, 2));
        TriangulationProblem tp;
        int st = tp.init(*model_, cost, W, pj, hasK_);
        if (st != STATUS_OK)
            return st;
        Mat r, Rx;
        if (!tp.residual(x, r, &Rx))
            return STATUS_NO_CONVERGENCE;
        Mat H, Phip, Phik;
        // A residual below 1e-8 (whitened, ~1e-8 sigma) makes the second-order terms of H and dPhi, which are
        // proportional to r, negligible: the Gauss-Newton form is then exact to that order.
        if (norm(r, NORM_INF) < 1e-8)
        {
            Mat Rp, Rk;
            if (!tp.inputJacobians(x, Rp, hasK_ ? &Rk : 0))
                return STATUS_NO_CONVERGENCE;
            H = Rx.t() * Rx;
            Phip = Rx.t() * Rp;
            if (hasK_)
                Phik = Rx.t() * Rk;
        }
        else
        {
            // Non-zero residual: differentiate Phi (analytic) by central differences. With these steps the
            // result agrees with the analytic zero-residual path to ~2e-9 relative where both apply.
            H.create(3, 3, CV_64F);
            Phip.create(3, n2, CV_64F);
            const double hx = 1e-6 * (1 + norm(x));
            for (int a = 0; a < 3; ++a)
            {
                Vec3d xp = x, xm = x, gp, gm;
                xp[a] += hx;
                xm[a] -= hx;
                if (!costGradient(*model_, cost, W, pj, xp, gp) || !costGradient(*model_, cost, W, pj, xm, gm))
                    return STATUS_NO_CONVERGENCE;
                for (int b = 0; b < 3; ++b)
                    H.at<double>(b, a) = (gp[b] - gm[b]) / (2 * hx);
            }
            std::vector<double> pp(pj, pj + n2);
            const double hp = 1e-4;  // px
            for (int c = 0; c < n2; ++c)
            {
                Vec3d gp, gm;
                pp[c] = pj[c] + hp;
                const bool okp = costGradient(*model_, cost, W, pp.data(), x, gp);
                pp[c] = pj[c] - hp;
                const bool okm = costGradient(*model_, cost, W, pp.data(), x, gm);
                pp[c] = pj[c];
                if (!okp || !okm)
                    return STATUS_NO_CONVERGENCE;
                for (int b = 0; b < 3; ++b)
                    Phip.at<double>(b, c) = (gp[b] - gm[b]) / (2 * hp);
            }
            if (hasK_)
            {
                Phik = Mat::zeros(3, np_, CV_64F);
                Mat k0;
                model_->getParams(k0);
                for (int i = 0; i < np_; ++i)
                {
                    if (covK_.at<double>(i, i) == 0 && biasK_.at<double>(i) == 0)
                        continue;  // this column multiplies nothing
                    const double hk = 1e-6 * std::max(1.0, std::abs(k0.at<double>(i)));
                    Mat kp = k0.clone(), km = k0.clone();
                    kp.at<double>(i) += hk;
                    km.at<double>(i) -= hk;
                    Vec3d gp, gm;
                    if (!costGradient(*model_->withParams(kp), cost, W, pj, x, gp) ||
                        !costGradient(*model_->withParams(km), cost, W, pj, x, gm))
                        return STATUS_NO_CONVERGENCE;
                    for (int b = 0; b < 3; ++b)
                        Phik.at<double>(b, i) = (gp[b] - gm[b]) / (2 * hk);
                }
            }
        }
        Mat Hinv;
        if (invert(H, Hinv, DECOMP_CHOLESKY) == 0 && invert(H, Hinv, DECOMP_SVD) == 0)
            return STATUS_PARALLEL_RAYS;
        Mat Aj = -Hinv * Phip;
        Aj.copyTo(A(Rect(n2 * j, 3 * j, n2, 3)));
        if (hasK_)
        {
            Mat Bj = -Hinv * Phik;
            Bj.copyTo(B.rowRange(3 * j, 3 * j + 3));
        }
    }
    return STATUS_OK;
}

// ---- Monte Carlo --------------------------------------------------------------------------------------

/** out = mean + L x for a square L (no temporaries: this runs once per Monte Carlo sample). L is the Cholesky
factor in the usual case but may be full (the eigen fallback of squareRoot), so every column is used. */
static void lowerTriangularAffine(const Mat& mean, const Mat& L, const Mat& x, Mat& out)
{
    const int n = L.rows;
    out.create(n, 1, CV_64F);
    const double* xv = x.ptr<double>();
    for (int i = 0; i < n; ++i)
    {
        const double* l = L.ptr<double>(i);
        double acc = mean.at<double>(i);
        for (int j = 0; j < n; ++j)
            acc += l[j] * xv[j];
        out.at<double>(i) = acc;
    }
}

//! SplitMix64: well-separated states for the per-block generators from (seed, block).
static uint64 mixSeed(uint64 seed, uint64 block)
{
    uint64 z = seed + 0x9E3779B97F4A7C15ULL * (block + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return z ? z : 0x2545F4914F6CDD1DULL;  // cv::RNG treats 0 as "default state"
}

MonteCarloSampler::MonteCarloSampler(const PointSetProblem& problem, uint64 seed, int blockSize)
    : prob_(problem), seed_(seed), blockSize_(blockSize)
{
    // OpenCV 4.6 fills RNG::gaussian's ziggurat tables lazily in unsynchronized statics: fill them here, on one
    // thread, before the blocks draw in parallel.
    RNG(1).gaussian(1.0);
}

void MonteCarloSampler::draw(int first, int count, const VectorFunction& g, Mat& Y, std::vector<uchar>& ok) const
{
    const int d = 3 * prob_.numPoints();
    Y.create(count, g.dims(), CV_64F);
    ok.assign(count, 0);
    if (count <= 0)
        return;
    const int firstBlock = first / blockSize_, lastBlock = (first + count - 1) / blockSize_;
    const Mat& Lp = prob_.sqrtCovP();
    const Mat& Lk = prob_.sqrtCovKActive();
    parallel_for_(Range(firstBlock, lastBlock + 1), [&](const Range& r) {
        Mat xp(Lp.rows, 1, CV_64F), xk(Lk.rows, 1, CV_64F), p, k;
        AutoBuffer<double, 48> y(d);
        for (int b = r.start; b < r.end; ++b)
        {
            RNG rng(mixSeed(seed_, (uint64)b));
            for (int i = 0; i < blockSize_; ++i)
            {
                const int s = b * blockSize_ + i;
                if (s >= first + count)
                    break;
                // Always draw, so that sample s has the same value whatever range is requested.
                for (int a = 0; a < xp.rows; ++a)
                    xp.at<double>(a) = rng.gaussian(1.0);
                for (int a = 0; a < xk.rows; ++a)
                    xk.at<double>(a) = rng.gaussian(1.0);
                if (s < first)
                    continue;
                lowerTriangularAffine(prob_.meanP(), Lp, xp, p);
                if (xk.rows > 0)
                    lowerTriangularAffine(prob_.meanKActive(), Lk, xk, k);
                ok[s - first] = prob_.evaluate(p, k, y.data()) == STATUS_OK && g.value(y.data(), Y.ptr<double>(s - first));
            }
        }
    });
}

//! Sorted good values of column c.
static std::vector<double> sortedColumn(const Mat& Y, const std::vector<uchar>& ok, int c)
{
    std::vector<double> v;
    v.reserve(Y.rows);
    for (int i = 0; i < Y.rows; ++i)
        if (ok[i])
            v.push_back(Y.at<double>(i, c));
    std::sort(v.begin(), v.end());
    return v;
}

//! Quantile q of sorted values, linear interpolation between order statistics (Hyndman-Fan type 7).
static double quantileSorted(const std::vector<double>& v, double q)
{
    q = std::min(1.0, std::max(0.0, q));
    const double h = (v.size() - 1) * q;
    const size_t lo = (size_t)std::floor(h);
    const size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - lo) * (v[hi] - v[lo]);
}

/** Standard error of the q-quantile from order statistics: the ranks n q -+ sqrt(n q (1-q)) bracket the
quantile with about 68% probability (binomial), so half the distance between those order statistics is
its standard error, with no density estimate. */
static double quantileStdErr(const std::vector<double>& v, double q)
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

void summarizeMonteCarlo(const Mat& Y, const std::vector<uchar>& ok, double probability, bool keepSamples,
                         FunctionEstimate& u)
{
    const int d = Y.cols;
    MonteCarloStatistics& mc = u.monteCarlo;
    mc.numSamples = Y.rows;
    mc.numFailed = (int)std::count(ok.begin(), ok.end(), 0);
    mc.probability = probability;
    const int n = mc.numSamples - mc.numFailed;
    if (n < 2)
    {
        u.status = STATUS_NO_CONVERGENCE;
        return;
    }
    Mat Yok(n, d, CV_64F);
    for (int i = 0, r = 0; i < Y.rows; ++i)
        if (ok[i])
            Y.row(i).copyTo(Yok.row(r++));
    // Two passes, in sample order: deterministic for a given seed. Plain loops: n is up to 10^6-10^7.
    Mat mean = Mat::zeros(1, d, CV_64F);
    double* mu = mean.ptr<double>();
    for (int i = 0; i < n; ++i)
    {
        const double* y = Yok.ptr<double>(i);
        for (int c = 0; c < d; ++c)
            mu[c] += y[c];
    }
    for (int c = 0; c < d; ++c)
        mu[c] /= n;
    Mat C = Mat::zeros(d, d, CV_64F), m4 = Mat::zeros(1, d, CV_64F);
    std::vector<double> e(d);
    for (int i = 0; i < n; ++i)
    {
        const double* y = Yok.ptr<double>(i);
        for (int c = 0; c < d; ++c)
            e[c] = y[c] - mu[c];
        for (int a = 0; a < d; ++a)
        {
            double* row = C.ptr<double>(a);
            for (int b = 0; b < d; ++b)
                row[b] += e[a] * e[b];
            m4.at<double>(a) += e[a] * e[a] * e[a] * e[a];
        }
    }
    C /= (n - 1);
    m4 /= n;
    u.mean = mean.t();
    u.covariance = C;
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
        const std::vector<double> v = sortedColumn(Yok, std::vector<uchar>(n, 1), c);
        mc.lower.at<double>(c) = quantileSorted(v, qlo);
        mc.upper.at<double>(c) = quantileSorted(v, qhi);
        mc.stderrLower.at<double>(c) = quantileStdErr(v, qlo);
        mc.stderrUpper.at<double>(c) = quantileStdErr(v, qhi);
    }
    // Squared Mahalanobis distances against chi2(d): the Kolmogorov-Smirnov distance.
    Mat Cinv;
    if (invert(C, Cinv, DECOMP_CHOLESKY) != 0)
    {
        Mat d2(n, 1, CV_64F);
        for (int i = 0; i < n; ++i)
        {
            const double* y = Yok.ptr<double>(i);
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
            d2.at<double>(i) = q;
        }
        std::vector<double> sorted(d2.begin<double>(), d2.end<double>());
        std::sort(sorted.begin(), sorted.end());
        const boost::math::chi_squared_distribution<double> chi2((double)d);
        double D = 0;
        for (int i = 0; i < n; ++i)
        {
            const double F = boost::math::cdf(chi2, std::max(0.0, sorted[i]));
            D = std::max(D, std::max((i + 1.0) / n - F, F - (double)i / n));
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
        mc.samples = Yok;
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv
