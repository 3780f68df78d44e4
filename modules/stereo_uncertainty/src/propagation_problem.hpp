// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// What the three propagators share: the validated stacked problem of M points measured together (inputs,
// their square-root covariances, the nominal estimate, the algorithm T as a black box, the linearization),
// and the Monte Carlo sampling and statistics.
#ifndef OPENCV_STEREO_UNCERTAINTY_PROPAGATION_PROBLEM_HPP
#define OPENCV_STEREO_UNCERTAINTY_PROPAGATION_PROBLEM_HPP

#include <vector>

#include "opencv2/stereo_uncertainty/propagation.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

/** A function g of the stacked estimated points y = (x^1, ..., x^M) (3M values, mm), whose error the
propagators estimate: the identity for the points themselves, a geometric measurement r for measurements. */
class VectorFunction
{
public:
    virtual ~VectorFunction() {}
    //! Number of outputs q.
    virtual int dims() const = 0;
    //! g(y) into out (q values); false where g is undefined (the sample or sigma point then fails).
    virtual bool value(const double* y, double* out) const = 0;
    //! dg/dy into J (q x 3M row-major); false where undefined.
    virtual bool jacobian(const double* y, double* J) const = 0;
};

//! g(y) = y.
class IdentityFunction CV_FINAL : public VectorFunction
{
public:
    explicit IdentityFunction(int n) : n_(n) {}
    int dims() const CV_OVERRIDE { return n_; }
    bool value(const double* y, double* out) const CV_OVERRIDE
    {
        std::copy(y, y + n_, out);
        return true;
    }
    bool jacobian(const double*, double* J) const CV_OVERRIDE
    {
        std::fill(J, J + n_ * n_, 0.0);
        for (int i = 0; i < n_; ++i)
            J[i * n_ + i] = 1.0;
        return true;
    }

private:
    int n_;
};

//! What a propagator estimates of g(y): the mean (q x 1), covariance (q x q) and Monte Carlo extras.
struct FunctionEstimate
{
    int status = STATUS_OK;
    Mat mean, covariance;
    MonteCarloStatistics monteCarlo;
};

/** M world points seen in N views, with the errors of their stacked image points (2NM) and of the calibration
(numParams). Random components: all 2NM image coordinates, and the calibration parameters whose variance is
not zero ("active"). */
class PointSetProblem
{
public:
    PointSetProblem(const Ptr<Triangulator>& triangulator, InputArray imagePoints, const InputErrors& errors,
                    InputArray truePoints);

    //! Checks `errors` for M points of the triangulator's model; throws naming the field.
    static void validate(const Triangulator& triangulator, int numPoints, const InputErrors& errors);

    //! A result with the status of the nominal triangulation and the method set; mean/bias/cov empty.
    PointSetUncertainty emptyResult(int method) const;

    int numPoints() const { return M_; }
    bool hasCalibrationError() const { return hasK_; }

    const Mat& covP() const { return covP_; }            //!< 2NM x 2NM
    const Mat& biasP() const { return biasP_; }          //!< 2NM x 1
    const Mat& covK() const { return covK_; }            //!< numParams x numParams (when hasCalibrationError)
    const Mat& biasK() const { return biasK_; }          //!< numParams x 1
    const Mat& meanP() const { return meanP_; }          //!< p-bar + E[p - p-bar], 2NM x 1
    const Mat& meanKActive() const { return meanKActive_; }  //!< active entries of k-bar + E[k - k-bar]
    const Mat& sqrtCovP() const { return sqrtCovP_; }    //!< lower Cholesky factor of Sigma_p
    const Mat& sqrtCovKActive() const { return sqrtCovK_; }  //!< square root of the active block of Sigma_k
    const Mat& nominal() const { return nominal_; }      //!< M x 3, T(p-bar, k-bar)
    const Mat& reference() const { return reference_; }  //!< M x 3, x-bar for the bias

    /** The algorithm T on stacked image points p (2NM x 1) with the active calibration entries kActive
    (the others at k-bar + bias), started from the nominal estimate; y receives 3M values. Returns a #Status
    (an invalid drawn calibration gives STATUS_INVALID_INPUT). */
    int evaluate(const Mat& p, const Mat& kActive, double* y) const;

    /** dx^/dp (3M x 2NM, block-diagonal) and dx^/dk (3M x numParams; empty without calibration error) at the
    nominal estimate, by the implicit function theorem (see LinearizationPropagator). */
    int linearize(Mat& A, Mat& B) const;

private:
    Ptr<Triangulator> tri_;
    Ptr<ImageFormationModel> model_;
    int N_ = 0, M_ = 0, np_ = 0;
    bool hasK_ = false;
    Mat pBar_, covP_, biasP_, covK_, biasK_, meanP_, kMean_, meanKActive_, sqrtCovP_, sqrtCovK_;
    std::vector<int> active_;
    Ptr<Triangulator> triMean_;  // T with the model at k-bar + E[k - k-bar]
    Mat nominal_, reference_;
    int status_ = STATUS_OK;
};

/** Draws Monte Carlo samples of a PointSetProblem. Sample s uses the random stream of block s / blockSize
(a cv::RNG seeded from the seed and the block index) at position s % blockSize, so its value depends on
(seed, s) only: any split of the work over threads or batches gives the same samples. */
class MonteCarloSampler
{
public:
    MonteCarloSampler(const PointSetProblem& problem, uint64 seed, int blockSize);
    //! Samples first .. first+count-1 mapped through g: Y (count x q) and ok (count flags), in parallel.
    void draw(int first, int count, const VectorFunction& g, Mat& Y, std::vector<uchar>& ok) const;

private:
    const PointSetProblem& prob_;
    uint64 seed_;
    int blockSize_;
};

//! Per-component mean, standard deviation and percentile bounds of the good samples: 1 x 4d.
Mat monteCarloFigures(const Mat& Y, const std::vector<uchar>& ok, double probability);

//! GUM S1 7.9.4: every figure's 2 s / sqrt(h) over the h batches is at most delta.
bool batchesConverged(const std::vector<Mat>& batchFigures, double delta);

/** Fills e.mean (d x 1), e.covariance, e.monteCarlo from all samples (failed ones counted, not used), in
sample order. Sets e.status to STATUS_NO_CONVERGENCE when fewer than 2 samples succeeded. */
void summarizeMonteCarlo(const Mat& Y, const std::vector<uchar>& ok, double probability, bool keepSamples,
                         FunctionEstimate& e);

/** The engine behind every propagator of this module: the estimate of g(y) for a stacked point problem.
Measurements use it through dynamic_cast on the propagator. */
class PropagatorCore
{
public:
    virtual ~PropagatorCore() {}
    virtual FunctionEstimate estimate(const PointSetProblem& problem, const VectorFunction& g) const = 0;
};

//! The PropagatorCore of a propagator of this module; throws StsNotImplemented for a user's own propagator.
const PropagatorCore& propagatorCore(const ErrorPropagator& propagator);

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_PROPAGATION_PROBLEM_HPP
