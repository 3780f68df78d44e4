// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// What the propagators share: the validated stacked problem of M points measured together (inputs, their
// square-root covariances, the nominal estimate, the algorithm T as a black box) and the function g of the
// points whose error they estimate. Each propagator is in its own file: linearization_propagator.cpp,
// unscented_propagator.cpp, monte_carlo_propagator.cpp (with monte_carlo_statistics.hpp).
#ifndef OPENCV_STEREO_UNCERTAINTY_POINT_SET_PROBLEM_HPP
#define OPENCV_STEREO_UNCERTAINTY_POINT_SET_PROBLEM_HPP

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
    const Triangulator& triangulator() const { return *tri_; }
    const ImageFormationModel& model() const { return *model_; }

    const Mat& imagePoints() const { return pBar_; }     //!< p-bar, 2NM x 1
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

/** The engine behind every propagator of this module: the estimate of g(y) for a stacked point problem.
Measurements use it through dynamic_cast on the propagator. */
class PropagatorCore
{
public:
    virtual ~PropagatorCore() {}
    virtual FunctionEstimate estimate(const PointSetProblem& problem, const VectorFunction& g) const = 0;
};

//! propagatePoints() of every propagator of the module: the estimate of the identity, reshaped to points.
PointSetUncertainty propagatePointsWith(const PropagatorCore& core, int method, const Ptr<Triangulator>& triangulator,
                                        InputArray imagePoints, const InputErrors& errors, InputArray truePoints);

//! The PropagatorCore of a propagator of this module; throws StsNotImplemented for a user's own propagator.
const PropagatorCore& propagatorCore(const ErrorPropagator& propagator);

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_POINT_SET_PROBLEM_HPP
