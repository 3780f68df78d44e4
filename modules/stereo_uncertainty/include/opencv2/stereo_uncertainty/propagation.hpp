// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_PROPAGATION_HPP
#define OPENCV_STEREO_UNCERTAINTY_PROPAGATION_HPP

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty/models.hpp"
#include "opencv2/stereo_uncertainty/triangulation.hpp"

namespace cv {
namespace stereo_uncertainty {

//! @addtogroup stereo_uncertainty_propagation
//! @{

//! The error estimation methods of section 2 of @cite Gorevoy2018.
enum PropagationMethod
{
    METHOD_LINEARIZATION = 0,  //!< eq. (8)-(10), LinearizationPropagator
    METHOD_UNSCENTED = 1,      //!< eq. (12)-(14), UnscentedPropagator
    METHOD_MONTE_CARLO = 2,    //!< the reference, MonteCarloPropagator
    METHOD_POINT_SAMPLING = 3  //!< beyond the paper: the points' Gaussian sampled through g, PointSamplingPropagator
};

/** @brief What is known of the errors of the inputs of triangulation: the input of every propagator.

The true image points p-bar are those given to the propagator; the measured ones are p = p-bar + e with
E[e] = imagePointBias and Cov[e] = imagePointCov, and the calibration used is k = k-bar + d with
E[d] = paramBias, Cov[d] = paramCov, independent of e (k-bar = the model's parameters).

For M world points measured together, the image points are stacked point-major: (p^1, p^2, ..., p^M), each
p^j = (u0, v0, u1, v1, ...) over the N views.
 */
struct CV_EXPORTS_W_SIMPLE InputErrors
{
    CV_WRAP InputErrors() {}
    /** Sigma_p, px^2, the covariance of the true image noise. Empty (the default): the triangulator's
    (Triangulator::getImagePointCov(), the identity, sigma_p = 1 px, when the triangulator was created without
    one), since the triangulator's weights and the image noise are the same matrix in most studies. Otherwise
    per point (the same for every point, points independent): 1x1 (sigma_p^2 I), 2N x 2 (each view's 2x2
    block) or 2N x 2N; or for M points jointly 2NM x 2NM. Must be symmetric positive definite. Give it
    explicitly to study a triangulator whose weights are not the noise (e.g. unweighted triangulation of
    anisotropic noise). */
    CV_PROP_RW Mat imagePointCov;
    //! E[p - p-bar], px: empty (zero), 2N values (the same for every point) or 2NM values.
    CV_PROP_RW Mat imagePointBias;
    /** Sigma_k, numParams x numParams in the model's paramNames() order, symmetric positive semi-definite
    (zero variance = a fixed parameter), or empty: no calibration error. */
    CV_PROP_RW Mat paramCov;
    //! E[k - k-bar]: empty (zero) or numParams values.
    CV_PROP_RW Mat paramBias;
};

//! A confidence ellipsoid {x : (x - center)^T Sigma^-1 (x - center) <= chi2_3(probability)}.
struct CV_EXPORTS_W_SIMPLE ConfidenceEllipsoid
{
    CV_WRAP ConfidenceEllipsoid() : probability(0) {}
    CV_PROP_RW Vec3d center;      //!< world frame, mm
    CV_PROP_RW Vec3d semiAxes;    //!< lengths of the semi-axes, mm, largest first
    CV_PROP_RW Matx33d axes;      //!< column i is the unit direction of semi-axis i (world frame)
    CV_PROP_RW double probability;  //!< P, in (0, 1)
};

/** @brief What a Monte Carlo run measured besides the mean and covariance (all zero/empty for the other
methods). d is the dimension of the estimated vector (3M for M points, 1 for a measurement). */
struct CV_EXPORTS_W_SIMPLE MonteCarloStatistics
{
    CV_WRAP MonteCarloStatistics() : numSamples(0), numFailed(0), probability(0), ksStatistic(0), ksCriticalValue(0) {}
    CV_PROP_RW int numSamples;   //!< samples drawn
    CV_PROP_RW int numFailed;    //!< samples whose triangulation failed: excluded from every statistic, reported here
    CV_PROP_RW Mat stderrMean;   //!< d x 1, Monte Carlo standard error of the mean (mm)
    CV_PROP_RW Mat stderrSigma;  //!< d x 1, Monte Carlo standard error of the standard deviations (mm)
    CV_PROP_RW double probability;  //!< P of the percentile intervals
    /** d x 1: the probabilistically symmetric percentile interval of each component, the (1-P)/2 and
    (1+P)/2 quantiles of the samples (mm). */
    CV_PROP_RW Mat lower, upper;
    CV_PROP_RW Mat stderrLower, stderrUpper;  //!< d x 1, standard errors of those bounds (order statistics)
    /** Kolmogorov-Smirnov distance between the empirical distribution of the squared Mahalanobis distances
    (w.r.t. the sample mean and covariance) and chi2 with d degrees of freedom. 0 for PointSamplingPropagator,
    whose samples of the points are Gaussian by construction (with ksCriticalValue 0 and mahalanobis empty). */
    CV_PROP_RW double ksStatistic;
    /** 1.628 / sqrt(n): Kolmogorov's asymptotic 1% critical value for a fully specified distribution. The
    distances use the sample mean and covariance, which makes ksStatistic smaller (Lilliefors), so this bound is
    conservative (see @ref stereo_uncertainty_monte_carlo). */
    CV_PROP_RW double ksCriticalValue;
    CV_PROP_RW Mat samples;      //!< (numSamples - numFailed) x d estimates, when MonteCarloPropagator::Params::keepSamples
    CV_PROP_RW Mat mahalanobis;  //!< their squared Mahalanobis distances, same rows, when keepSamples
};
// (line comments, so that OpenCV's Python binding generator does not take them for the next class's docstring)
//! @var MonteCarloStatistics::upper
//! d x 1: the (1+P)/2 quantile of the samples of each component (mm), the upper bound of the percentile interval.
//! @var MonteCarloStatistics::stderrLower
//! d x 1: the standard error of each lower bound (mm), from the order statistics.
//! @var MonteCarloStatistics::stderrUpper
//! d x 1: the standard error of each upper bound (mm), from the order statistics.

//! @brief The estimated error of one triangulated point.
struct CV_EXPORTS_W_SIMPLE PointUncertainty
{
    CV_WRAP PointUncertainty() : status(STATUS_OK), method(METHOD_LINEARIZATION) {}
    CV_PROP_RW Vec3d mean;          //!< E[x^], world frame, mm
    CV_PROP_RW Vec3d bias;          //!< E[x^ - x-bar], mm
    CV_PROP_RW Matx33d covariance;  //!< Sigma_x, mm^2, order (x, y, z)
    CV_PROP_RW int status;          //!< a #Status; when not STATUS_OK the other fields are unspecified
    CV_PROP_RW int method;          //!< the #PropagationMethod that produced it
    CV_PROP_RW MonteCarloStatistics monteCarlo;  //!< Monte Carlo extras (d = 3)
    //! Standard deviations sqrt(diag(covariance)), mm.
    CV_WRAP Vec3d sigma() const;
    /** The confidence ellipsoid of probability P around the mean (chi2 quantile with 3 degrees of freedom).
    @throws cv::Exception StsOutOfRange if P is not in (0, 1). */
    CV_WRAP ConfidenceEllipsoid ellipsoid(double probability = 0.9545) const;
};

//! @brief The joint estimated error of M triangulated points measured together.
struct CV_EXPORTS_W_SIMPLE PointSetUncertainty
{
    CV_WRAP PointSetUncertainty() : status(STATUS_OK), method(METHOD_LINEARIZATION) {}
    CV_PROP_RW Mat mean;        //!< M x 3 CV_64F, E[x^j], mm
    CV_PROP_RW Mat bias;        //!< M x 3 CV_64F, mm
    /** 3M x 3M CV_64F, point-major (x1, y1, z1, x2, ...), mm^2. With calibration error the points are correlated
    even when their image errors are independent: the off-diagonal blocks are not zero. */
    CV_PROP_RW Mat covariance;
    CV_PROP_RW int status;      //!< a #Status (of the first point that failed)
    CV_PROP_RW int method;      //!< the #PropagationMethod
    CV_PROP_RW MonteCarloStatistics monteCarlo;  //!< Monte Carlo extras (d = 3M)
    //! Point j alone (its 3x3 block; for Monte Carlo the per-point extras are left empty).
    CV_WRAP PointUncertainty point(int j) const;
};

/** @brief A function g of M world points measured together, whose error ErrorPropagator::propagateFunction()
estimates: the points themselves (propagatePoints()), a geometric measurement (MeasurementPropagator), or your own.

The points are y = (x^1, ..., x^M), 3M values point-major (x1, y1, z1, x2, ...), world frame, mm; g has q
outputs. A function is written for a given M (the rows of the image points it is propagated with).

**Thread safety.** value() and jacobian() are called concurrently (Monte Carlo and the unscented transform
evaluate in parallel): they must not modify shared state.
 */
class CV_EXPORTS PointFunction
{
public:
    virtual ~PointFunction();
    //! Number of outputs q.
    virtual int dims() const = 0;
    /** @brief g(y).
    @param y 3M values, point-major, mm.
    @param g output, q values.
    @return STATUS_OK (0), or a non-zero status saying why g is not defined at y (e.g. MEASUREMENT_DEGENERATE).
    A propagator reports it as the status of its result; Monte Carlo counts the sample as failed instead. */
    virtual int value(const double* y, double* g) const = 0;
    /** @brief dg/dy, q x 3M row-major (used by linearization).
    @return as value(). */
    virtual int jacobian(const double* y, double* J) const = 0;
};

/** @brief What the caller of ErrorPropagator::propagateFunction() asks for besides the moments of g. The
propagator's own parameters are never changed: these apply to the one call. */
struct CV_EXPORTS PropagationOptions
{
    PropagationOptions() : probability(0), keepSamples(false) {}
    /** P of the percentile intervals of a method that samples (MonteCarloStatistics::lower and upper, and in
    MonteCarloPropagator's adaptive mode the bounds whose convergence it monitors), in (0, 1); 0 (default): the
    propagator's own (MonteCarloPropagator::Params::probability). Ignored by the methods without samples. */
    double probability;
    /** Return the samples of g in MonteCarloStatistics::samples (a method that samples; also when its own
    parameters do not keep them). Default false. */
    bool keepSamples;
};

//! What a propagator estimates of a function g of the points (ErrorPropagator::propagateFunction()).
struct CV_EXPORTS FunctionUncertainty
{
    FunctionUncertainty() : status(STATUS_OK), method(METHOD_LINEARIZATION) {}
    /** STATUS_OK, a #Status of the triangulation (of the nominal points or of a sigma point), or g's own status.
    When not STATUS_OK only nominalPoints may be set (and is empty if the nominal triangulation failed). */
    int status;
    int method;      //!< the #PropagationMethod of the propagator (or a user propagator's own value)
    Mat mean;        //!< q x 1 CV_64F, E[g(x^)]
    Mat covariance;  //!< q x q CV_64F, Cov[g(x^)]
    /** M x 3 CV_64F, T(p-bar, k-bar): the points triangulated from the true image points with the model's
    calibration (world frame, mm); empty when that triangulation failed (status says why). */
    Mat nominalPoints;
    /** Monte Carlo extras (d = q); for a method without samples all zero/empty. monteCarlo.samples holds the
    samples of g when PropagationOptions::keepSamples asked for them (or the propagator's own parameters keep them). */
    MonteCarloStatistics monteCarlo;
    /** PointSamplingPropagator's check of its assumption that the points are Gaussian: the largest skewness of a
    point predicted from its bias (see PointSamplingPropagator); 0 for the other methods. */
    double pointSkewness = 0;
    /** PointSamplingPropagator: pointSkewness exceeds PointSamplingPropagator::Params::maxPointSkewness, the
    points are too skewed for its Gaussian (the result is returned, status STATUS_OK, but its mean may be off by
    more than 0.05 sigma: compare with Monte Carlo). false for the other methods. */
    bool nonGaussianPoints = false;
};

/** @brief Estimates the error of triangulated points from the errors of the image points and of the calibration.

One interface for the three methods of @cite Gorevoy2018 (linearization, the unscented transform, Monte
Carlo), for any model and any triangulation cost: the triangulator passed in is the algorithm T.

**Your own method.** Derive from ErrorPropagator and implement method() and propagateFunction(): the points
(propagatePoints(), propagatePoint(), propagateBatch()) and the measurements (MeasurementPropagator) then use
it as they use the built-in ones.

**Thread safety.** Immutable after create(); the const methods may be called concurrently.
 */
class CV_EXPORTS_W ErrorPropagator : public Algorithm
{
public:
    //! The #PropagationMethod.
    CV_WRAP virtual int method() const = 0;

    /** @brief The error of a function g of M world points measured together: the core every other method of
    the class and MeasurementPropagator are built on.
    @param triangulator the algorithm T (its model, cost and weights).
    @param imagePoints the true image points p-bar, M x 2N (one point per row), px.
    @param errors the image and calibration errors.
    @param g the function of the M points (PointFunction).
    @param options what the caller needs of a method that samples (the probability of its percentile intervals,
    the samples).
    @throws cv::Exception as propagatePoints(), and (StsOutOfRange) naming options.probability when it is
    neither 0 nor in (0, 1). A failure of T or of g is a status, not an exception.
     */
    virtual FunctionUncertainty propagateFunction(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                                  const InputErrors& errors, const PointFunction& g,
                                                  const PropagationOptions& options = PropagationOptions()) const = 0;

    /** @brief The joint error of M world points measured together (eq. (11) and the stacked UT).
    @param triangulator the algorithm T (its model, cost and weights).
    @param imagePoints the true image points p-bar, M x 2N (one point per row), px.
    @param errors the image and calibration errors.
    @param truePoints optional M x 3 true world points x-bar (mm) for the bias; default T(p-bar, k-bar).
    @throws cv::Exception for inputs of the wrong size, covariances that are not symmetric PSD (PD for
    Sigma_p) or not finite. A failure of T on the nominal data is a status, not an exception.
    The default is propagateFunction() of the identity.
     */
    CV_WRAP virtual PointSetUncertainty propagatePoints(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                                        const InputErrors& errors,
                                                        InputArray truePoints = noArray()) const;

    //! The error of one world point: propagatePoints() with M = 1. imagePoints has 2N values.
    CV_WRAP PointUncertainty propagatePoint(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                            const InputErrors& errors, InputArray truePoint = noArray()) const;

    /** @brief The errors of many independent points (each with the per-point errors), in parallel.
    @param triangulator the algorithm T.
    @param imagePoints K x 2N true image points, px.
    @param errors the per-point errors (imagePointCov per point; calibration errors are applied to each point
    separately, so the joint correlation between points is not computed — use propagatePoints() for that).
    @param means output K x 3 CV_64F, mm.
    @param covariances output K x 9 CV_64F, row-major 3x3 per point, mm^2.
    @param biases optional output K x 3 CV_64F (w.r.t. T(p-bar, k-bar)).
    @param status optional output K x 1 CV_32S #Status: a row with a NaN or Inf entry gets STATUS_INVALID_INPUT
    (and NaN results) while the other rows are computed; only a bad argument common to all rows throws.

    A MonteCarloPropagator draws each row from its own random stream, seeded from (Params::seed, row index)
    (row 0 from Params::seed itself, as propagatePoint() does): identical rows get independent samples, and the
    results do not depend on the number of threads.
     */
    CV_WRAP void propagateBatch(const Ptr<Triangulator>& triangulator, InputArray imagePoints, const InputErrors& errors,
                                OutputArray means, OutputArray covariances, OutputArray biases = noArray(),
                                OutputArray status = noArray()) const;
};

/** @brief Linearization, eq. (8)-(10) of @cite Gorevoy2018.

x^ = T(p, k) is the minimizer of C(x, p, k) = |r(x, p, k)|^2; by the implicit function theorem (Zhang 1998)
dx^/dp = -H^-1 dPhi/dp and dx^/dk = -H^-1 dPhi/dk, Phi = grad_x C, H = dPhi/dx, so
Sigma_x = (dx^/dp) Sigma_p (dx^/dp)^T + (dx^/dk) Sigma_k (dx^/dk)^T and
bias = (dx^/dp) E[p - p-bar] + (dx^/dk) E[k - k-bar] (first order: zero for unbiased inputs).
At a zero residual (the true image points of a design study) the second-derivative terms of H and dPhi
multiply r = 0 and vanish, so the general form is exactly the Gauss-Newton form of eq. (8)-(10) with the
analytic Jacobians dr/dx, dr/dp, dr/dk — also for the ray-distance cost, whose weights depend on x (their
derivatives multiply b = 0). With a non-zero residual (measured image points) the full H, dPhi/dp and dPhi/dk:
H in closed form (the pinhole projection's second derivatives; the ray-distance cost's), dPhi/dp exactly for
the reprojection cost, the rest by central differences of the analytic gradient Phi. With the triangulator's
weights equal to Sigma_p this gives Sigma_x = N_p^-1 of eq. (8).
 */
class CV_EXPORTS_W LinearizationPropagator : public ErrorPropagator
{
public:
    //! Creates the propagator (it has no parameters).
    CV_WRAP static Ptr<LinearizationPropagator> create();
};

/** @brief The scaled unscented transform, eq. (12)-(14) of @cite Gorevoy2018 (symmetric 2m+1 scheme).

The random vector is (p, k) with mean (p-bar + E[p - p-bar], k-bar + E[k - k-bar]) and covariance
diag(Sigma_p, Sigma_k). Components of zero variance (fixed calibration parameters, or all of k without
calibration error) are constants, not random: they are left out of the vector, so m counts only the
random components (m = 2NM without calibration error, as in the paper). Keeping m0 such components in the
vector would be the same as this UT with kappa + m0 instead of kappa (sigmaPoints() keeps them: there m is
the full dimension of what it is given). The square root of (m+lambda)Sigma
is the Cholesky factor L (columns of L) of the random block; if that block is only semi-definite
(perfectly correlated parameters) the symmetric eigen-decomposition square root is used instead.

lambda = alpha^2 (m + kappa) - m; weights w_m0 = lambda/(m+lambda), w_c0 = w_m0 + (1 - alpha^2 + beta),
w_i = 1/(2(m+lambda)). The centre weights are negative when lambda < 0 (kappa < m(1/alpha^2 - 1)): the
covariance estimate is then not guaranteed positive semi-definite, and a negative variance of any output is
reported as STATUS_NEGATIVE_VARIANCE (not clamped to 0). alpha <= 0 or m + lambda <= 0 is rejected.
 */
class CV_EXPORTS_W UnscentedPropagator : public ErrorPropagator
{
public:
    //! The scaling parameters of the UT (\f$\alpha, \beta, \kappa\f$ of eq. (12)-(13)).
    struct CV_EXPORTS_W_SIMPLE Params
    {
        //! The paper's setting: alpha = 1, beta = 0, kappa = 4.
        CV_WRAP Params() : alpha(1.0), beta(0.0), kappa(4.0) {}
        CV_PROP_RW double alpha;  //!< spread of the sigma points, > 0. Default 1 (the paper's).
        CV_PROP_RW double beta;   //!< prior knowledge of the distribution (2 is optimal for a Gaussian). Default 0 (the paper's).
        CV_PROP_RW double kappa;  //!< secondary scaling. Default 4 (the paper's).
    };
    //! @throws cv::Exception StsOutOfRange when alpha <= 0 or a parameter is not finite.
    CV_WRAP static Ptr<UnscentedPropagator> create(const UnscentedPropagator::Params& params = UnscentedPropagator::Params());
    //! The parameters it was created with.
    CV_WRAP virtual UnscentedPropagator::Params getParams() const = 0;

    /** @brief The sigma points and weights of eq. (12) for a random vector.
    @param mean m x 1 mean.
    @param cov m x m symmetric positive semi-definite covariance (zero-variance components give sigma points
    equal to the mean in that component, and still count in m here).
    @param points output (2m+1) x m CV_64F, row l is sigma point l (row 0 the mean, then +columns, then -columns).
    @param weightsMean output (2m+1) x 1 CV_64F.
    @param weightsCov output (2m+1) x 1 CV_64F.
    @throws cv::Exception when m + lambda <= 0.
     */
    CV_WRAP virtual void sigmaPoints(InputArray mean, InputArray cov, OutputArray points, OutputArray weightsMean,
                                     OutputArray weightsCov) const = 0;
};

/** @brief Monte Carlo simulation: the reference method.

Draws p ~ N(p-bar + E[p - p-bar], Sigma_p) and k ~ N(k-bar + E[k - k-bar], Sigma_k), triangulates each draw
with the same algorithm T (Triangulator::triangulatePoint(); by default its solve starts at each draw's linear
prediction, the same optimum: Params::linearStart), and reports the sample mean, bias and
covariance plus MonteCarloStatistics. Samples whose triangulation fails are counted in numFailed.

**Determinism.** Samples are drawn in blocks of 1024 with one cv::RNG per block, seeded from Params::seed and
the block index, and statistics are accumulated in sample order: the same seed gives the same numbers
whatever the number of threads.

**Adaptive mode** (Params::tolerance > 0), after JCGM 101:2008 (GUM Supplement 1), 7.9: batches of
Params::batchSize samples are drawn until, over the h batches so far, twice the standard deviation of the
batch results divided by sqrt(h) is below the tolerance for every reported figure (each component's mean,
standard deviation, and percentile interval bounds), or Params::maxSamples is reached. The results are then
computed from all samples.
 */
class CV_EXPORTS_W MonteCarloPropagator : public ErrorPropagator
{
public:
    //! Sample counts, seed and intervals of the simulation; the fixed or the adaptive mode.
    struct CV_EXPORTS_W_SIMPLE Params
    {
        //! The defaults below (fixed mode, 10^5 samples).
        CV_WRAP Params() : numSamples(100000), seed(20181206), probability(0.9545), keepSamples(false), tolerance(0),
                           batchSize(10000), maxSamples(10000000), linearStart(true) {}
        CV_PROP_RW int numSamples;      //!< samples in the fixed mode, >= 2. Default 10^5 (the paper's).
        CV_PROP_RW int seed;            //!< random seed. Default 20181206. int: OpenCV 4.6's cv2 cannot set int64
        /** P of the percentile intervals of MonteCarloStatistics, in (0, 1). Default 0.9545 (2 sigma). A
        caller of propagateFunction() may ask for another P for its call (PropagationOptions::probability), as
        MeasurementPropagator does with its own Params::probability. */
        CV_PROP_RW double probability;
        /** Keep the estimates and their Mahalanobis distances in MonteCarloStatistics. Default false.
        (propagateFunction() also keeps them when its caller asks, PropagationOptions::keepSamples.) */
        CV_PROP_RW bool keepSamples;
        /** Adaptive mode: the numerical tolerance delta (mm, or the measurement's unit) of every reported figure;
        0 (default) = fixed mode with numSamples. */
        CV_PROP_RW double tolerance;
        CV_PROP_RW int batchSize;   //!< adaptive mode: samples per batch, >= 100. Default 10^4 (GUM S1 7.9.2).
        CV_PROP_RW int maxSamples;  //!< adaptive mode: upper bound of the samples drawn. Default 10^7.
        /** Samples of the image points alone (no calibration error, the fixed-size solver, the reprojection cost):
        start each sample's solve at its linear prediction x-bar + (dx^/dp)(p - p-bar) instead of the midpoint of
        its back-projected rays, and skip the back-projections where the model knows they succeed (the pinhole
        rig's views with only k1 k2 k3). The same optimum to the solver's tolerance (~1e-12 relative) and the
        same status, in about three quarters of the time; a sample that does not end clearly at an optimum is
        solved as Triangulator::triangulatePoint() solves it. false: every sample exactly as triangulatePoint().
        Default true. */
        CV_PROP_RW bool linearStart;
    };
    //! @throws cv::Exception StsOutOfRange for numSamples < 2, probability outside (0, 1), tolerance < 0, ...
    CV_WRAP static Ptr<MonteCarloPropagator> create(const MonteCarloPropagator::Params& params = MonteCarloPropagator::Params());
    //! The parameters it was created with.
    CV_WRAP virtual MonteCarloPropagator::Params getParams() const = 0;
};

//! A propagator by method with default parameters (a #PropagationMethod).
CV_EXPORTS_W Ptr<ErrorPropagator> createErrorPropagator(int method);

/** @brief Predicted error of points triangulated by a two-camera rig, with cv::stereoCalibrate's arguments.

@param cameraMatrix1 3x3 camera matrix of camera 1, px.
@param distCoeffs1 distortion of camera 1 (4, 5, 8, 12 or 14 coefficients, or empty).
@param cameraMatrix2 3x3 camera matrix of camera 2.
@param distCoeffs2 distortion of camera 2.
@param R rotation from camera-1 to camera-2 coordinates (3x3 or 3x1 rotation vector).
@param T translation, mm: x2 = R x1 + T.
@param imagePoints1 K points in image 1 (Kx2 or vector<Point2f/2d>), px: the true (or measured) points.
@param imagePoints2 K points in image 2, px.
@param imagePointCov Sigma_p of (u1, v1, u2, v2), as InputErrors::imagePointCov (px^2).
@param calibrationCov Sigma_k in PinholeRigModel's parameter order (camera 1's block, then camera 2's;
camera 1's pose block is zero for a stereoCalibrate rig), or empty for no calibration error.
@param points3d output K x 3 CV_64F, E[x^], camera-1 frame, mm.
@param pointCovs output K x 9 CV_64F, row-major covariance per point, mm^2.
@param status optional output K x 1 CV_32S #Status.
@param method a #PropagationMethod (default linearization).
@sa ErrorPropagator, PinholeRigModel::create, triangulateStereoPoints
 */
CV_EXPORTS_W void estimateStereoPointUncertainty(InputArray cameraMatrix1, InputArray distCoeffs1,
                                                 InputArray cameraMatrix2, InputArray distCoeffs2, InputArray R,
                                                 InputArray T, InputArray imagePoints1, InputArray imagePoints2,
                                                 InputArray imagePointCov, InputArray calibrationCov,
                                                 OutputArray points3d, OutputArray pointCovs,
                                                 OutputArray status = noArray(), int method = METHOD_LINEARIZATION);

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_PROPAGATION_HPP
