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

namespace cv {
namespace stereo_uncertainty {

namespace {

const int kBlockSize = 1024;  // samples per random stream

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
        Eigen::MatrixXd W = es.eigenvectors();  // y = mean + W z, z ~ N(0, I)
        for (int a = 0; a < n; ++a)
            W.col(a) *= std::sqrt(std::max(0.0, lambda(a)));
        u.pointSkewness = predictedPointSkewness(pts.mean, pts.nominalPoints, S);
        u.nonGaussianPoints = u.pointSkewness > params_.maxPointSkewness;

        // 2. Samples of the Gaussian through g only. Block b's stream is seeded from a master stream (seed), so
        // sample s depends on (seed, s) only, whatever the threads.
        const int K = params_.numSamples, q = g.dims();
        const int blocks = (K + kBlockSize - 1) / kBlockSize;
        std::vector<uint64> blockSeeds(blocks);
        RNG master((uint64)(unsigned)params_.seed + 1);
        for (uint64& s : blockSeeds)
        {
            // In sequence (the operands of | are unsequenced): the high word first, as g++ and clang did.
            const uint64 hi = (unsigned)master.next();
            s = (hi << 32) | (unsigned)master.next();
            if (s == 0)
                s = 1;  // cv::RNG treats 0 as "the default state"
        }
        const Eigen::Map<const Eigen::VectorXd> mean(pts.mean.ptr<double>(), n);
        Mat Y(K, q, CV_64F);
        std::vector<uchar> ok(K, 0);
        parallel_for_(Range(0, blocks), [&](const Range& r) {
            Eigen::VectorXd z(n), y(n);
            for (int b = r.start; b < r.end; ++b)
            {
                RNG rng(blockSeeds[b]);
                for (int s = b * kBlockSize; s < std::min(K, (b + 1) * kBlockSize); ++s)
                {
                    for (int i = 0; i < n; ++i)
                        z(i) = rng.gaussian(1.0);
                    y.noalias() = mean + W * z;
                    ok[s] = g.value(y.data(), Y.ptr<double>(s)) == STATUS_OK;
                }
            }
        });
        // 3. Their statistics, as for Monte Carlo samples, without the Kolmogorov-Smirnov test of the Mahalanobis
        // distances: the samples are Gaussian by construction when g is the identity, and a measurement has no
        // use for it (it was half the time of a call: a chi2 CDF in long double per sample).
        const double P = options.probability > 0 ? options.probability : params_.probability;
        std::vector<Mat> samples(1, Y);
        Y.release();
        u.status = detail::summarizeMonteCarlo(samples, ok, P, params_.keepSamples || options.keepSamples, u.mean,
                                               u.covariance, u.monteCarlo, false);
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
