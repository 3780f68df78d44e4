// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// What the propagators share: the validated stacked problem of M points measured together (inputs, their
// square-root covariances, the nominal estimate, the algorithm T as a black box) and the frame of their
// propagateFunction() (the function g of the points is a public PointFunction). Each propagator is in its own file: linearization_propagator.cpp,
// unscented_propagator.cpp, monte_carlo_propagator.cpp (with monte_carlo_statistics.hpp).
#ifndef OPENCV_STEREO_UNCERTAINTY_POINT_SET_PROBLEM_HPP
#define OPENCV_STEREO_UNCERTAINTY_POINT_SET_PROBLEM_HPP

#include <vector>

#include "opencv2/stereo_uncertainty/propagation.hpp"
#include "backprojection_domain.hpp"
#include "in_place_params.hpp"
#include "triangulation_solver.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

//! g(y) = y: the points themselves (ErrorPropagator::propagatePoints()).
class IdentityFunction CV_FINAL : public PointFunction
{
public:
    explicit IdentityFunction(int n) : n_(n) {}
    int dims() const CV_OVERRIDE { return n_; }
    int value(const double* y, double* out) const CV_OVERRIDE
    {
        std::copy(y, y + n_, out);
        return STATUS_OK;
    }
    int jacobian(const double*, double* J) const CV_OVERRIDE
    {
        std::fill(J, J + n_ * n_, 0.0);
        for (int i = 0; i < n_; ++i)
            J[i * n_ + i] = 1.0;
        return STATUS_OK;
    }

private:
    int n_;
};

/** M world points seen in N views, with the errors of their stacked image points (2NM) and of the calibration
(numParams). Random components: all 2NM image coordinates, and the calibration parameters whose variance is
not zero ("active"). */
class PointSetProblem
{
public:
    /** Validates the inputs (throws naming the argument or field) and triangulates the nominal points; an
    empty errors.imagePointCov is the triangulator's. */
    PointSetProblem(const Ptr<Triangulator>& triangulator, InputArray imagePoints, const InputErrors& errors);

    //! Checks `errors` for M points of the triangulator's model; throws naming the field.
    static void validate(const Triangulator& triangulator, int numPoints, const InputErrors& errors);

private:
    /** validate(), keeping what it computed: Sigma_p and E[p - p-bar] stacked for the M points (2NM x 2NM and
    2NM x 1), and errors.paramCov checked (empty when it is). */
    static void validate(const Triangulator& triangulator, int numPoints, const InputErrors& errors, Mat& covP,
                         Mat& biasP, Mat& covK);

public:

    //! The #Status of the nominal triangulation T(p-bar, k-bar).
    int status() const { return status_; }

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
    const Mat& nominal() const { return nominal_; }      //!< M x 3, T(p-bar, k-bar) (when status() is STATUS_OK)
    const Mat& whitener() const { return whiten_; }      //!< W of the triangulator's Sigma_p (its cost's weights)

    class CalibrationSample;
    class LinearStart;

    /** The algorithm T on stacked image points p (2NM values) with the active calibration entries kActive
    (the others at k-bar + bias), as Triangulator::triangulatePoint() without a guess; y receives 3M values. `sample` is the
    calling thread's model for drawn calibrations (unused without calibration error). Returns a #Status (an
    invalid drawn calibration gives STATUS_INVALID_CALIBRATION). With `start`, each point's solve starts at its linear
    prediction where that applies (LinearStart): the same optimum and status. */
    int evaluate(const double* p, const double* kActive, double* y, CalibrationSample& sample,
                 const LinearStart* start = 0) const;

private:
    Ptr<Triangulator> tri_;
    Ptr<ImageFormationModel> model_;
    int N_ = 0, M_ = 0, np_ = 0;
    bool hasK_ = false;
    Mat pBar_, covP_, biasP_, covK_, biasK_, meanP_, kMean_, meanKActive_, sqrtCovP_, sqrtCovK_;
    std::vector<int> active_;
    // T as evaluate() runs it: the triangulator's cost, whitener and settings, once for all samples.
    int cost_ = COST_REPROJECTION;
    Mat whiten_;
    bool diagonalWhitener_ = false;  // isDiagonalWhitener(whiten_)
    SolverSettings triSettings_;
    Ptr<ImageFormationModel> meanModel_;  // the model at k-bar + E[k - k-bar]
    Mat nominal_;
    int status_ = STATUS_OK;
};

/** What evaluate() keeps for one thread from sample to sample: the model at drawn calibrations, a copy of the
problem's model whose parameters are updated in place (the module's models, detail::InPlaceParams), or, for other
models, rebuilt by withParams(); empty (no copy) when the problem draws no calibration parameter. And T's
workspace, initialized anew for every point. */
class PointSetProblem::CalibrationSample
{
public:
    explicit CalibrationSample(const PointSetProblem& problem);
    //! The model with the active entries kActive (the others at k-bar + bias); null where it is not a valid model.
    const ImageFormationModel* at(const double* kActive);
    //! The triangulation workspace of this thread (triangulatePointWith()).
    TriangulationProblem& problem() { return problem_; }

private:
    const PointSetProblem& prob_;
    Ptr<ImageFormationModel> model_;
    InPlaceParams* inPlace_ = 0;  // model_ as an InPlaceParams (null for other models)
    std::vector<double> k_;
    TriangulationProblem problem_;
};

/** Monte Carlo's start of T for samples of the image points only (no calibration drawn, no bias, the fixed-size
solver, the reprojection cost): point j's solve from x_j + A_j (p_j - p-bar_j), its nominal estimate moved by the
linearization's dx^/dp, instead of the midpoint of its back-projected rays. That start is within O(|p - p-bar|^2)
of the optimum (the midpoint: O(|p - p-bar|)), so the two Gauss-Newton evaluations T takes end at the same optimum
(to the solver's tolerance, ~1e-12 relative), and the back-projections, ~a quarter of T's work, are skipped where
the model says they certainly succeed (BackprojectionDomain) - T's other checks are repeated at the result. A
sample outside that, or whose solve from the linear start does not end clearly at an optimum with a small cost,
runs T as it is. Empty (T everywhere) when it does not apply. */
class PointSetProblem::LinearStart
{
public:
    //! Empty when !enabled or where it does not apply.
    LinearStart(const PointSetProblem& problem, bool enabled);
    bool empty() const { return !domain_; }
    //! T of point j from its linear start: true with x and status ok where that is T's result, else false (run T).
    bool triangulate(const ImageFormationModel& model, int j, const double* p, Vec3d& x, TriangulationProblem& tp) const;

private:
    const PointSetProblem& prob_;
    const BackprojectionDomain* domain_ = 0;
    Mat A_;  // 3M x 2NM, block diagonal: dx^/dp at the nominal estimates
};

/** The Monte Carlo seed of row `row` of ErrorPropagator::propagateBatch(): `seed` itself for row 0, otherwise a
SplitMix64 mix of (seed, row) (non-negative, as Params::seed is an int). */
int monteCarloRowSeed(int seed, int row);

/** dx^/dp (3M x 2NM, block-diagonal) and dx^/dk (3M x numParams; empty without calibration error) at the
nominal estimate, by the implicit function theorem (LinearizationPropagator, eq. (8)-(10)); also the error
budget's sensitivities. Returns a #Status. */
int linearizePointSet(const PointSetProblem& problem, Mat& A, Mat& B);

/** dx^/dp (3 x 2N, row-major, into A) of one point by the implicit function theorem at its estimate x = T(p),
for the triangulator's model, (resolved) cost and whitener W: linearizePointSet() of that point without
calibration error. Returns a #Status. */
int linearizePoint(const ImageFormationModel& model, const ProjectionHessian* second, int cost, const Mat& W,
                   const double* p, const Vec3d& x, double* A);

/** Implemented by propagators with a direct path for ErrorPropagator::propagatePoint(): one point of the
triangulator's model, without the PointSetProblem's Mat inputs, copies and validations. */
class SinglePointPropagation
{
public:
    virtual ~SinglePointPropagation() {}
    /** propagatePoint(triangulator, imagePoints, errors, truePoint) into u; false (u untouched) for inputs the
    direct path does not take, which the general path then handles (including the exceptions for bad ones). */
    virtual bool propagateSinglePoint(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                      const InputErrors& errors, InputArray truePoint, PointUncertainty& u) const = 0;
};

//! The propagator's direct path, or null (propagators of other classes).
const SinglePointPropagation* singlePointPropagation(const ErrorPropagator& propagator);
//! The same for the UnscentedPropagator (unscented_propagator.cpp).
const SinglePointPropagation* unscentedSinglePointPropagation(const ErrorPropagator& propagator);

//! The n values of a 1-channel CV_64F continuous row or column vector, all finite, into out; false otherwise.
bool readFiniteVector(const Mat& m, int n, double* out);
//! The same for an InputArray (a Mat is read in place, without a header copy).
bool readFiniteVector(InputArray a, int n, double* out);

/** Whether errors.imagePointCov `given` is empty or, in one of its per-point forms (InputErrors::imagePointCov),
expands to exactly the triangulator's Sigma_p `cov` (2N x 2N, checked by Triangulator::create()): it is then
valid, and the general path's stacked Sigma_p has the same values (the direct paths' condition). */
bool isTriangulatorCov(const Mat& given, const Mat& cov);

//! Throws StsOutOfRange naming options.probability unless it is 0 (the propagator's own) or in (0, 1).
void checkPropagationOptions(const PropagationOptions& options);

/** ErrorPropagator::propagateFunction() of every propagator of the module: the problem, the result's method,
status and nominal points, then estimate(problem, result) fills the rest when the nominal triangulation
succeeded. */
template <class Estimate>
FunctionUncertainty propagateFunctionWith(int method, const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                          const InputErrors& errors, Estimate estimate)
{
    const PointSetProblem problem(triangulator, imagePoints, errors);
    FunctionUncertainty u;
    u.method = method;
    u.status = problem.status();
    if (u.status != STATUS_OK)
        return u;
    u.nominalPoints = problem.nominal().clone();
    estimate(problem, u);
    return u;
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_POINT_SET_PROBLEM_HPP
