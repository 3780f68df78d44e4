// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Point sampling (PointSamplingPropagator in point_sampling.hpp): the points' joint Gaussian from a point
// propagator (the UT by default), then samples of that Gaussian mapped through the function g of the points
// alone (no triangulation per sample), summarized like Monte Carlo samples.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "monte_carlo_statistics.hpp"
#include "point_set_problem.hpp"
#include "opencv2/stereo_uncertainty/point_sampling.hpp"

#include <Eigen/Eigenvalues>
#include <boost/random/sobol.hpp>

namespace cv {
namespace stereo_uncertainty {

namespace {

// Samples in kReplicates independent randomizations of a Sobol sequence: their scatter is the standard error.
const int kReplicates = 8;

typedef boost::random::qrng_detail::sobol_lattice<uint64, 64, boost::random::default_sobol_table> SobolLattice;

/** Sobol points 0 .. count-1 in n dimensions (Joe and Kuo's direction numbers, boost's table), in Gray-code
order (the same set), each coordinate XOR-ed with shift[a] (a random digital shift: every point is then
uniform on the cube and the first 2^m points stay a (t, m, n)-net), as standard normals (AS 241): the n x count
matrix Z, one column per point. */
void shiftedSobolNormals(const SobolLattice& lattice, int n, const uint64* shift, int count, Eigen::MatrixXd& Z)
{
    Z.resize(n, count);
    std::vector<uint64> x(n, 0);
    for (int k = 0; k < count; ++k)
    {
        if (k > 0)
        {
            int j = 0;  // point k = point k-1 XOR direction number j, j the lowest set bit of k
            while (!((k >> j) & 1))
                ++j;
            const auto v = lattice.iter_at((size_t)n * j);
            for (int a = 0; a < n; ++a)
                x[a] ^= v[a];
        }
        for (int a = 0; a < n; ++a)  // the upper 53 bits, centred in their cell: never 0 or 1
            Z(a, k) = detail::standardNormalQuantile(((double)((x[a] ^ shift[a]) >> 11) + 0.5) * 0x1p-53);
    }
}

void checkPointSamplingParams(const PointSamplingPropagator::Params& p)
{
    if (p.numSamples < 2)
        CV_Error(Error::StsOutOfRange, format("params.numSamples must be >= 2, got %d", p.numSamples));
    if (!(p.probability > 0 && p.probability < 1))
        CV_Error(Error::StsOutOfRange, format("params.probability must be in (0, 1), got %g", p.probability));
    if (!(p.maxPointSkewness >= 0) || !std::isfinite(p.maxPointSkewness))
        CV_Error(Error::StsOutOfRange, format("params.maxPointSkewness must be finite and >= 0, got %g", p.maxPointSkewness));
}

/** The points' skewness predicted from their bias: for each point j and principal axis a of its covariance
block (variance lambda_a, direction v_a), 6 |b_j . v_a| / sqrt(lambda_a), b_j = E[x^j] - T(p-bar, k-bar); the
largest. For a point that is a quadratic function of one Gaussian variable (the depth, about 1/disparity), the
bias is c sigma^2 and the skewness 6 c sigma, so this is its skewness to first order. */
double predictedPointSkewness(const Mat& mean, const Mat& nominal, const Eigen::MatrixXd& S)
{
    double worst = 0;
    for (int j = 0; j < nominal.rows; ++j)
    {
        const Eigen::Matrix3d C = S.block<3, 3>(3 * j, 3 * j);
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
        const double lmax = es.eigenvalues().maxCoeff();
        Eigen::Vector3d b;
        for (int i = 0; i < 3; ++i)
            b(i) = mean.at<double>(3 * j + i) - nominal.at<double>(j, i);
        for (int a = 0; a < 3; ++a)
        {
            const double l = es.eigenvalues()(a);
            if (l > 1e-12 * lmax && l > 0)
                worst = std::max(worst, 6 * std::abs(b.dot(es.eigenvectors().col(a))) / std::sqrt(l));
        }
    }
    return worst;
}

/** The standard errors of MonteCarloStatistics from R replicates' figures (monteCarloFigures(): mean, sigma,
lower, upper per component): each the standard deviation of the R values over sqrt(R). A replicate without
two good samples has NaN figures: the i.i.d. standard errors are then kept. */
void replicateStandardErrors(const std::vector<Mat>& figures, MonteCarloStatistics& mc)
{
    const int R = (int)figures.size(), d = figures[0].cols / 4;
    Mat* out[4] = {&mc.stderrMean, &mc.stderrSigma, &mc.stderrLower, &mc.stderrUpper};
    for (int f = 0; f < 4; ++f)
        for (int c = 0; c < d; ++c)
        {
            double sum = 0, sq = 0;
            for (const Mat& x : figures)
                sum += x.at<double>(f * d + c);
            const double m = sum / R;
            for (const Mat& x : figures)
                sq += (x.at<double>(f * d + c) - m) * (x.at<double>(f * d + c) - m);
            const double se = std::sqrt(sq / (R - 1) / R);
            if (std::isfinite(se))
                out[f]->at<double>(c) = se;
        }
}

/** The sampling basis: W (n x n) with W W^T = S, its columns the principal axes of S scaled by sqrt(lambda), the
largest variance first (the leading coordinates of a Sobol sequence are its best distributed ones). The
eigensolver's arbitrary choices are replaced by a convention, so that W, and every figure computed from the
samples, is continuous in S: flipping one axis is another digital shift of its Sobol coordinate, a new draw of the
result (a jump of the size of its sampling error), and rounding noise in S (an exact zero of either sign, a
repeated eigenvalue split by 1e-16) decided it.
- Each axis v points along the fixed weights t (t_a in (1, 2), distinct, incommensurate): t . v > 0.
- Eigenvalues closer than kClusterGap lambda_max to their neighbour form a cluster, whose axes within its
  eigenspace (which rounding turns arbitrarily) are replaced by the eigenvectors of t restricted to that space,
  V_c^T diag(t) V_c (largest first, R): W_c = V_c Lambda_c^(1/2) R = S_c^(1/2) (V_c R), still W_c W_c^T =
  V_c Lambda_c V_c^T. S_c^(1/2) (the cluster's part of S^(1/2)) and the axes V_c R depend on the eigenspace
  only, which is continuous in S while the cluster stays kClusterGap lambda_max apart from the others.
A perturbation dS now turns an axis by ~ |dS| / gap <= |dS| / (kClusterGap lambda_max); the one jump left is a
gap crossing kClusterGap lambda_max itself. */
Eigen::MatrixXd samplingBasis(const Eigen::VectorXd& lambda, const Eigen::MatrixXd& V)
{
    const double kClusterGap = 1e-8;
    const int n = (int)lambda.size();
    Eigen::VectorXd t(n);
    for (int a = 0; a < n; ++a)  // 1 + frac((a + 1) / golden ratio)
    {
        const double f = (a + 1) * 0.6180339887498949;
        t(a) = 1 + (f - std::floor(f));
    }
    const double lmax = std::max(0.0, lambda.maxCoeff());
    Eigen::MatrixXd W(n, n);
    // Eigen sorts the eigenvalues ascending: column n-1-a of V is the a-th largest.
    for (int first = 0; first < n;)
    {
        int end = first + 1;
        while (end < n && lambda(n - end) - lambda(n - 1 - end) <= kClusterGap * lmax)
            ++end;
        const int k = end - first;
        Eigen::MatrixXd Vc(n, k);
        Eigen::VectorXd sq(k);
        for (int c = 0; c < k; ++c)
        {
            Vc.col(c) = V.col(n - 1 - first - c);
            sq(c) = std::sqrt(std::max(0.0, lambda(n - 1 - first - c)));
        }
        Eigen::MatrixXd R = Eigen::MatrixXd::Identity(k, k);
        if (k > 1)
        {
            const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> et(Vc.transpose() * t.asDiagonal() * Vc);
            R = et.eigenvectors().rowwise().reverse();
        }
        const Eigen::MatrixXd axes = Vc * R, Wc = Vc * sq.asDiagonal() * R;
        for (int c = 0; c < k; ++c)
            W.col(first + c) = t.dot(axes.col(c)) < 0 ? Eigen::VectorXd(-Wc.col(c)) : Eigen::VectorXd(Wc.col(c));
        first = end;
    }
    return W;
}

class PointSamplingPropagatorImpl CV_FINAL : public PointSamplingPropagator
{
public:
    PointSamplingPropagatorImpl(const Params& p, const Ptr<ErrorPropagator>& points) : params_(p), points_(points) {}
    int method() const CV_OVERRIDE { return METHOD_POINT_SAMPLING; }
    Params getParams() const CV_OVERRIDE { return params_; }
    Ptr<ErrorPropagator> getPointPropagator() const CV_OVERRIDE { return points_; }
    String getDefaultName() const CV_OVERRIDE { return "StereoUncertainty.PointSamplingPropagator"; }

    FunctionUncertainty propagateFunction(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                          const InputErrors& errors, const PointFunction& g,
                                          const PropagationOptions& options) const CV_OVERRIDE
    {
        detail::checkPropagationOptions(options);
        if (!triangulator)
            CV_Error(Error::StsNullPtr, "triangulator must not be null");
        const int M = detail::toPointMatrix(imagePoints, 2 * triangulator->getModel()->numViews(), "imagePoints").rows;
        const int n = 3 * M;
        // 1. The points' joint Gaussian (with their bias and, with calibration error, their correlation).
        const FunctionUncertainty pts =
            points_->propagateFunction(triangulator, imagePoints, errors, detail::IdentityFunction(n));
        FunctionUncertainty u;
        u.method = METHOD_POINT_SAMPLING;
        u.status = pts.status;
        u.nominalPoints = pts.nominalPoints;
        if (u.status != STATUS_OK)
            return u;
        if (!cv::checkRange(pts.mean) || !cv::checkRange(pts.covariance))
        {
            u.status = STATUS_INVALID_INPUT;
            return u;
        }
        Eigen::MatrixXd S(n, n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                S(i, j) = 0.5 * (pts.covariance.at<double>(i, j) + pts.covariance.at<double>(j, i));
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
        const Eigen::VectorXd lambda = es.eigenvalues();
        const double lmax = std::max(0.0, lambda.maxCoeff());
        // Rounding makes a singular PSD matrix's zero eigenvalues about -1e-16 lambda_max: not a negative
        // variance. Anything below -1e-9 lambda_max is (a UT with negative centre weights).
        if (lambda.minCoeff() < -1e-9 * lmax || !(lmax > 0))
        {
            u.status = STATUS_NEGATIVE_VARIANCE;
            return u;
        }
        u.pointSkewness = predictedPointSkewness(pts.mean, pts.nominalPoints, S);
        u.nonGaussianPoints = u.pointSkewness > params_.maxPointSkewness;

        // 2. Samples of the Gaussian through g only: y = mean + W z, z from R randomly shifted copies of the first
        // K / R Sobol points (randomized quasi-Monte Carlo), along the principal axes by decreasing variance
        // (samplingBasis(): continuous in S). Replicate r's shifts come
        // from a stream seeded with (seed, r), so every sample depends on (seed, its index) only, whatever
        // the threads.
        const int K = params_.numSamples, q = g.dims();
        if (n > (int)boost::random::default_sobol_table::max_dimension)
            CV_Error(Error::StsOutOfRange, format("point sampling: at most %d coordinates of points (%d points), got %d",
                                                  (int)boost::random::default_sobol_table::max_dimension,
                                                  (int)boost::random::default_sobol_table::max_dimension / 3, n));
        const int R = K >= 2 * kReplicates ? kReplicates : 1;
        std::vector<int> start(R + 1, 0);
        for (int r = 0; r < R; ++r)
            start[r + 1] = start[r] + K / R + (r < K % R ? 1 : 0);
        std::vector<uint64> shifts((size_t)R * n);
        RNG master((uint64)(unsigned)params_.seed + 1);
        for (uint64& s : shifts)
        {
            // In sequence (the operands of | are unsequenced): the high word first.
            const uint64 hi = (unsigned)master.next();
            s = (hi << 32) | (unsigned)master.next();
        }
        const Eigen::MatrixXd Wd = samplingBasis(lambda, es.eigenvectors());  // y = mean + Wd z, z ~ N(0, I)
        const SobolLattice lattice(n);
        const Eigen::Map<const Eigen::VectorXd> mean(pts.mean.ptr<double>(), n);
        Mat Y(K, q, CV_64F);
        std::vector<uchar> ok(K, 0);
        parallel_for_(Range(0, R), [&](const Range& range) {
            Eigen::MatrixXd Z, X;
            for (int r = range.start; r < range.end; ++r)
            {
                shiftedSobolNormals(lattice, n, &shifts[(size_t)r * n], start[r + 1] - start[r], Z);
                X.noalias() = Wd * Z;
                X.colwise() += mean;
                for (int k = 0; k < X.cols(); ++k)
                    ok[start[r] + k] = g.value(X.col(k).data(), Y.ptr<double>(start[r] + k)) == STATUS_OK;
            }
        });
        // The standard errors of the mean, sigma and the bounds: the scatter of the R replicates' own figures
        // (the i.i.d. formulas would overstate them several times over for these points).
        const double P = options.probability > 0 ? options.probability : params_.probability;
        std::vector<Mat> figures;
        if (R > 1)
            for (int r = 0; r < R; ++r)
            {
                const std::vector<uchar> okr(ok.begin() + start[r], ok.begin() + start[r + 1]);
                figures.push_back(detail::monteCarloFigures(Y.rowRange(start[r], start[r + 1]), okr, P));
            }
        // 3. Their statistics, as for Monte Carlo samples, without the Kolmogorov-Smirnov test of the Mahalanobis
        // distances: the samples are Gaussian by construction when g is the identity, and a measurement has no
        // use for it (it was half the time of a call: a chi2 CDF in long double per sample).
        std::vector<Mat> samples(1, Y);
        Y.release();
        u.status = detail::summarizeMonteCarlo(samples, ok, P, params_.keepSamples || options.keepSamples, u.mean,
                                               u.covariance, u.monteCarlo, false);
        if (u.status == STATUS_OK && R > 1)
            replicateStandardErrors(figures, u.monteCarlo);
        return u;
    }

private:
    Params params_;
    Ptr<ErrorPropagator> points_;
};

}  // namespace

Ptr<PointSamplingPropagator> PointSamplingPropagator::create(const Params& params,
                                                             const Ptr<ErrorPropagator>& pointPropagator)
{
    checkPointSamplingParams(params);
    return makePtr<PointSamplingPropagatorImpl>(params, pointPropagator ? pointPropagator
                                                                        : Ptr<ErrorPropagator>(UnscentedPropagator::create()));
}

}  // namespace stereo_uncertainty
}  // namespace cv
