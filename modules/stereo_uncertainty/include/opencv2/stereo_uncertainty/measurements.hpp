// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_MEASUREMENTS_HPP
#define OPENCV_STEREO_UNCERTAINTY_MEASUREMENTS_HPP

#include <vector>

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty/propagation.hpp"
#include "opencv2/stereo_uncertainty/utility.hpp"

namespace cv {
namespace stereo_uncertainty {

//! @addtogroup stereo_uncertainty_measurements
//! @{

/** @brief Outcome of evaluating a measurement, and the measurement-specific failures of an estimate.

The values start at 100 so that they never collide with a #Status: MeasurementUncertainty::status holds either.
 */
enum MeasurementStatus
{
    MEASUREMENT_OK = 0,            //!< the outputs are valid (equal to STATUS_OK)
    /** r or its gradient is not defined at these points: coincident points (a segment of zero length, a line
    through two equal points), collinear plane or triangle points, a point on the line or plane it is measured
    from (the distance is 0 and not differentiable), an angle of 0 or pi (not differentiable). */
    MEASUREMENT_DEGENERATE = 100,
    /** Interval analysis: the region reaches a degenerate configuration where r's formula divides by an
    interval containing 0, so interval arithmetic gives no finite bound (the interval is (-inf, inf)). */
    MEASUREMENT_UNBOUNDED = 101,
    /** A method's result (a moment or an interval bound) came out NaN or infinite although its inputs were
    valid: a numerical failure, reported instead of the non-finite numbers (which are then not valid). */
    MEASUREMENT_NOT_FINITE = 102
};

/** @brief Short lower-case name of a #MeasurementStatus or a #Status ("ok", "degenerate", "unbounded",
"not_finite", or statusName() of a #Status). */
CV_EXPORTS_W String measurementStatusName(int status);

/** @brief A geometric measurement: a scalar function r of M world points (section 2 of @cite Gorevoy2018).

The points are given as 3M numbers, point-major: (x1, y1, z1, x2, y2, z2, ...) in the world frame (mm); the
gradient of r is ordered the same way (1 x 3M). Built-in measurements: SegmentLength (M = 2, mm),
TriangleArea (3, mm^2), PointLineDistance (3, mm), PointPlaneDistance (4, mm), AngleBetweenSegments (3 or 4,
rad), PolylineLength (M >= 2, mm). Each checks its degenerate configurations explicitly: value() and
gradient() then return MEASUREMENT_DEGENERATE, never NaN.

**Your own measurement.** Derive from Measurement and implement numPoints(), kind() and value(). gradient()
defaults to central differences, intervalValue() to "not available" (then ANALYSIS_INTERVAL throws
StsNotImplemented for it; ANALYSIS_MOMENTS and ANALYSIS_ELLIPSOID need only value() and gradient()).
@code
class Height : public cv::stereo_uncertainty::Measurement  // z of the first point above the second
{
public:
    int numPoints() const CV_OVERRIDE { return 2; }
    cv::String kind() const CV_OVERRIDE { return "height"; }
    int value(const double* x, int, double& r) const CV_OVERRIDE { r = x[2] - x[5]; return MEASUREMENT_OK; }
};
@endcode

**Thread safety.** Measurements are immutable: all const methods may be called concurrently.
 */
class CV_EXPORTS_W Measurement : public Algorithm
{
public:
    /** The step of the default (numerical) gradient: component i uses h_i = kNumericStep * max(1, |x_i|) (mm),
    a central difference (r(x + h_i e_i) - r(x - h_i e_i)) / (2 h_i). Its truncation error is O(h^2 r''') and
    its rounding error about 1e-16 |r| / h: for r and its derivatives of order 1 in mm units, about 1e-10
    relative. */
    static const double kNumericStep;

    //! Number of points M (for PolylineLength: the minimum, 2).
    CV_WRAP virtual int numPoints() const = 0;
    //! Whether the measurement takes m points. Default: m == numPoints(); PolylineLength: m >= 2.
    CV_WRAP virtual bool acceptsNumPoints(int m) const;
    /** Short name: "length", "area", "point-line", "point-plane", "angle", "polyline" for the built-ins (the
    tool's --kind). */
    CV_WRAP virtual String kind() const = 0;
    //! Unit of r: "mm" (default), "mm^2" (area), "rad" (angle).
    CV_WRAP virtual String unit() const;

    /** @brief r at the points (the core, allocation-free for the built-ins).
    @param points 3 * numPoints values, point-major (x1, y1, z1, x2, ...), world frame, mm.
    @param numPoints M (acceptsNumPoints(M) is true).
    @param r output, valid when MEASUREMENT_OK is returned.
    @return MEASUREMENT_OK or MEASUREMENT_DEGENERATE (r undefined: e.g. a line through two coincident points).
     */
    virtual int value(const double* points, int numPoints, double& r) const = 0;

    /** @brief dr/dx at the points, 3M values in the order of the points.
    @return MEASUREMENT_OK or MEASUREMENT_DEGENERATE (r or its gradient undefined: e.g. a segment of zero
    length). The default is central differences of value() with steps kNumericStep; it returns
    MEASUREMENT_DEGENERATE when value() fails at any of the 6M points. */
    virtual int gradient(const double* points, int numPoints, double* grad) const;

    /** @brief An enclosure of r over a box, for ANALYSIS_INTERVAL (see ia).
    @param coords 3M affine forms of the coordinates, point-major, over common variables e_j in [-1, 1].
    @param numPoints M.
    @param r output enclosure of {r(x) : x = coords(e), e in the box}.
    @return MEASUREMENT_OK, MEASUREMENT_UNBOUNDED (r is only bounded by entire(), e.g. the box contains
    coincident line points) or MEASUREMENT_DEGENERATE.
    @throws cv::Exception (StsNotImplemented) by the default: the measurement has no interval evaluation. */
    virtual int intervalValue(const ia::AffineForm* coords, int numPoints, ia::Interval& r) const;

    /** @brief Why r or its gradient is undefined at the points ("points 1 and 2 coincide"), empty when they are
    defined. The default reports value() or gradient() failing; the built-ins say which points. */
    virtual String degeneracy(const double* points, int numPoints) const;

    /** @brief r and optionally its gradient at M points.
    @param points M x 3 (1-channel, CV_64F or CV_32F) or a vector of Point3d/Point3f, world frame, mm.
    @param value output r (in unit()), valid when MEASUREMENT_OK is returned.
    @param gradient optional output 1 x 3M CV_64F, dr/d(x1, y1, z1, x2, ...).
    @return a #MeasurementStatus.
    @throws cv::Exception (StsBadSize) naming `points` when the number of points is not accepted, (StsBadArg)
    naming the entry when a coordinate is NaN or infinite.
     */
    CV_WRAP int evaluate(InputArray points, CV_OUT double& value, OutputArray gradient = noArray()) const;
};

/** @brief Length of the segment between two points: r = |x2 - x1| (mm).
Degenerate (gradient undefined, value 0) when the points coincide. */
class CV_EXPORTS_W SegmentLength : public Measurement
{
public:
    //! The measurement (stateless).
    CV_WRAP static Ptr<SegmentLength> create();
};

/** @brief Area of the triangle of three points: r = |(x2 - x1) x (x3 - x1)| / 2 (mm^2).
Degenerate (gradient undefined, value 0) when the points are collinear (or two coincide). */
class CV_EXPORTS_W TriangleArea : public Measurement
{
public:
    //! The measurement (stateless).
    CV_WRAP static Ptr<TriangleArea> create();
};

/** @brief Distance of point 1 from the line through points 2 and 3:
r = |(x1 - x2) x (x3 - x2)| / |x3 - x2| (mm). Degenerate when points 2 and 3 coincide (no line) or point 1 is
on the line (the distance is 0 and not differentiable). */
class CV_EXPORTS_W PointLineDistance : public Measurement
{
public:
    //! The measurement (stateless).
    CV_WRAP static Ptr<PointLineDistance> create();
};

/** @brief Distance of point 1 from the plane through points 2, 3, 4: r = |n . (x1 - x2)| / |n| with
n = (x3 - x2) x (x4 - x2) (mm). Degenerate when points 2, 3, 4 are collinear (no plane) or point 1 is on the
plane (the distance is 0 and not differentiable). */
class CV_EXPORTS_W PointPlaneDistance : public Measurement
{
public:
    //! The measurement (stateless).
    CV_WRAP static Ptr<PointPlaneDistance> create();
};

/** @brief Angle between two segments, in [0, pi] (rad), computed as atan2(|u x v|, u . v) (accurate at every
angle).
- 3 points: the angle at the vertex x2 between u = x1 - x2 and v = x3 - x2;
- 4 points: the angle between the directions u = x2 - x1 and v = x4 - x3.

Degenerate when a segment has zero length (no direction), and for angles of exactly 0 or pi (the gradient is
not defined there). */
class CV_EXPORTS_W AngleBetweenSegments : public Measurement
{
public:
    //! @throws cv::Exception (StsOutOfRange) unless numPoints is 3 or 4.
    CV_WRAP static Ptr<AngleBetweenSegments> create(int numPoints = 3);
};

/** @brief Length of the polyline through M >= 2 points in order: r = sum_j |x_{j+1} - x_j| (mm).
Degenerate when two consecutive points coincide. numPoints() is the minimum, 2. */
class CV_EXPORTS_W PolylineLength : public Measurement
{
public:
    //! The measurement (stateless).
    CV_WRAP static Ptr<PolylineLength> create();
};

/** @brief A built-in measurement by its kind() name.
@param kind "length", "area", "point-line", "point-plane", "angle" or "polyline".
@param numPoints for "angle", 3 (at a vertex, the default when 0) or 4 (two segments); ignored otherwise.
@throws cv::Exception (StsBadArg) for an unknown kind; the message lists the accepted ones. */
CV_EXPORTS_W Ptr<Measurement> createMeasurement(const String& kind, int numPoints = 0);

/** @brief What MeasurementPropagator does with the propagator's output. */
enum MeasurementAnalysis
{
    /** r's own moments through the propagator: linearization eq. (11) (first order through r),
    the UT of the whole chain p_r -> points -> r, eq. (14), or Monte Carlo. Interval: E[r] -+ z_P sigma_r
    (z_P = normalQuantile((1 + P)/2)) for linearization and the UT; for Monte Carlo the probabilistically
    symmetric percentile interval ((1 - P)/2 cut on each side) and the shortest coverage interval. */
    ANALYSIS_MOMENTS = 0,
    /** The paper's proposal (section 2, end): the stacked points' mean m and covariance Sigma_y (3M x 3M) by
    the propagator, a confidence region of probability P for them, then interval arithmetic on r's formula over
    that region. Correlation is handled as the paper says, after Jiang et al. 2016: the points are written as
    y = m + T z with decorrelated variables z (Cov[z] = I; T T^T = Sigma_y, see #MeasurementDecorrelation for
    T), in which the region is a box |z_j| <= h (see #MeasurementRegion for h); the transform is carried into r
    by giving r's formula every coordinate as the exact affine form y_i = m_i + sum_j T_ij z_j (ia::AffineForm)
    (Measurement::intervalValue()). The result encloses r over the whole box. */
    ANALYSIS_INTERVAL = 1,
    /** Beyond the paper: the exact range of r over the confidence ellipsoid
    {y : (y - m)^T Sigma_y^-1 (y - m) <= chi2_d(P)}, min and max of r by constrained optimization in the
    whitened coordinates w (y = m + V diag(sqrt(lambda)) w, |w|^2 <= chi2_d(P)). For SegmentLength it is solved
    exactly: r^2 is a quadratic in w, and its extrema over the ball reduce to a 1-D secular equation for the
    Lagrange multiplier (with the "hard case" handled). For any other measurement: Newton iterations on the KKT
    system grad r = mu w, |w| = rho (the Hessian by central differences of the gradient; backtracking, and a
    projected-gradient fallback), started from +- rho times the gradient direction at the centre (+ for the
    maximum, - for the minimum) and from -+ rho times the 3 principal curvature directions (a short
    segment-like r grows fastest along those), followed by a projected ascent inside the ball when the
    multiplier shows that the extremum is interior (a fold of r, e.g. an angle reaching pi). This is a local method: the range found is inside the exact one, and equal to it
    unless r has a better local extremum that no start reaches (the unit tests compare it with the exact
    segment solution and with sampled surfaces). Never wider than ANALYSIS_INTERVAL with
    REGION_CIRCUMSCRIBED_BOX (the box contains the ellipsoid). Both region analyses use Sigma_y's positive
    part: eigenvalues at or below 1e-12 lambda_max are dropped (directions without randomness, and the negative
    eigenvalues of a UT estimate with negative centre weights, which is then indefinite and has no ellipsoid of
    its own), i.e. the region of the nearest PSD matrix V diag(max(lambda, 0)) V^T; d defaults to the number of
    kept eigenvalues. */
    ANALYSIS_ELLIPSOID = 2
};

/** @brief The decorrelating transform of ANALYSIS_INTERVAL: y = m + T z, Cov[z] = I, T T^T = Sigma_y.

Both turn the confidence ellipsoid into the ball |z|^2 <= chi2_d(P), whose circumscribed box
|z_j| <= sqrt(chi2_d(P)) is the default region; they differ in the box (any rotation of z keeps the ball but
turns the box), and interval arithmetic's bound depends on it (see @ref stereo_uncertainty_methods_measurements
for the size of the effect on the paper's segment).
 */
enum MeasurementDecorrelation
{
    /** T = Sigma_y^(1/2), the symmetric square root (default). Unique, and block-diagonal when the points are
    independent (no calibration error): each point is decorrelated on its own and the box never mixes
    points. */
    DECORRELATION_SYMMETRIC = 0,
    /** T = V diag(sqrt(lambda)) from the eigendecomposition Sigma_y = V diag(lambda) V^T: z_j are the principal
    axes of the ellipsoid, the literal reading of Jiang et al. 2016. Not unique when eigenvalues repeat, which
    happens in symmetric configurations (the two end points of a segment centred on the axis of a symmetric
    system have equal eigenvalues): the eigenvectors then mix the points arbitrarily, and the bound changes
    with the (rounding-dependent) choice. */
    DECORRELATION_PRINCIPAL_AXES = 1
};

/** @brief The confidence region of the M points used by ANALYSIS_INTERVAL: a box |z_j| <= h in the
decorrelated variables z (unit variances; the transform is a MeasurementDecorrelation).

The paper asks for "the chi2 quantile of the chosen probability" with x^ assumed normal: the region that has
probability P under that assumption is the ellipsoid (y - m)^T Sigma_y^-1 (y - m) <= chi2_d(P), d the number of
random dimensions (3M). Interval arithmetic needs a box, so the default is the box circumscribing that
ellipsoid. It contains the ellipsoid, so P(y in box) >= P and the interval [r-, r+] covers r^ with probability
at least P: conservative, and the only choice for which r(ellipsoid) (ANALYSIS_ELLIPSOID) is always inside the
interval bound. The alternatives are for comparison.
 */
enum MeasurementRegion
{
    //! h = sqrt(chi2_d(P)): the box circumscribing the chi2 ellipsoid (default; P(box) >= P).
    REGION_CIRCUMSCRIBED_BOX = 0,
    /** h = normalQuantile((1 + P^(1/d))/2): the box whose probability is exactly P (the z_j are independent
    normals). Smaller than the circumscribed box, not containing the ellipsoid. */
    REGION_PROBABILITY_BOX = 1,
    /** h = normalQuantile((1 + P)/2): each z_j's own P-interval. Its probability is only P^d (0.76 for d = 6
    and P = 0.9545): not a P region (anti-conservative). */
    REGION_MARGINAL_BOX = 2
};

/** @brief An interval [lower, upper] with its (nominal) coverage probability. */
struct CV_EXPORTS_W_SIMPLE Interval
{
    //! [0, 0] of probability 0.
    CV_WRAP Interval() : lower(0), upper(0), probability(0) {}
    //! [lower_, upper_] of probability probability_.
    Interval(double lower_, double upper_, double probability_) : lower(lower_), upper(upper_), probability(probability_) {}
    CV_PROP_RW double lower;        //!< lower bound, in the measurement's unit
    CV_PROP_RW double upper;        //!< upper bound
    CV_PROP_RW double probability;  //!< P
    //! upper - lower.
    CV_WRAP double width() const { return upper - lower; }
    //! lower <= r <= upper.
    CV_WRAP bool contains(double r) const { return lower <= r && r <= upper; }
};

/** @brief The estimated error of a measurement r.

Which fields each analysis fills (the others are 0 or empty):
- all: trueValue, status, method, analysis, interval.
- ANALYSIS_MOMENTS: mean, bias, sigma; with Monte Carlo also the fields below the line.
- ANALYSIS_INTERVAL, ANALYSIS_ELLIPSOID: mean, bias, sigma are r's moments by the same propagator (as
  ANALYSIS_MOMENTS would give them); points holds the stacked points' mean and covariance the region was built
  from; regionQuantile the chi2_d(P) (or per-axis z^2 for the boxes other than REGION_CIRCUMSCRIBED_BOX) and
  regionDof the d used.
 */
struct CV_EXPORTS_W_SIMPLE MeasurementUncertainty
{
    CV_WRAP MeasurementUncertainty()
        : trueValue(0), mean(0), bias(0), sigma(0), status(STATUS_OK), method(METHOD_LINEARIZATION),
          analysis(ANALYSIS_MOMENTS), regionQuantile(0), regionDof(0), stderrMean(0), stderrSigma(0), stderrLower(0),
          stderrUpper(0), stderrShortestLower(0), stderrShortestUpper(0), skewness(0), stderrSkewness(0),
          numSamples(0), numFailed(0), pointSkewness(0), nonGaussianPoints(false)
    {}
    CV_PROP_RW double trueValue;  //!< r-bar = r(true points)
    CV_PROP_RW double mean;       //!< E[r^]
    CV_PROP_RW double bias;       //!< E[r^ - r-bar]
    CV_PROP_RW double sigma;      //!< standard deviation of r^
    CV_PROP_RW Interval interval; //!< the analysis' interval of probability P (see #MeasurementAnalysis)
    /** STATUS_OK, a #Status of the triangulation (of the nominal points, or of a sigma point), or a
    #MeasurementStatus (r degenerate at the linearization or a sigma point; an unbounded interval; a result that
    is not finite). When not STATUS_OK only trueValue, method and analysis are valid; with STATUS_OK every
    number reported is finite. */
    CV_PROP_RW int status;
    CV_PROP_RW int method;        //!< the #PropagationMethod of the propagator
    CV_PROP_RW int analysis;      //!< the #MeasurementAnalysis
    CV_PROP_RW PointSetUncertainty points;  //!< ANALYSIS_INTERVAL / ANALYSIS_ELLIPSOID: the points' mean and covariance
    CV_PROP_RW double regionQuantile;       //!< the squared half-width factor of the region (e.g. chi2_d(P))
    CV_PROP_RW int regionDof;               //!< d

    // ---- Monte Carlo and point sampling (ANALYSIS_MOMENTS with a propagator that samples) ----
    CV_PROP_RW double stderrMean;   //!< standard error of mean
    CV_PROP_RW double stderrSigma;  //!< standard error of sigma
    CV_PROP_RW double stderrLower;  //!< standard error of interval.lower (order statistics)
    CV_PROP_RW double stderrUpper;  //!< standard error of interval.upper
    /** The shortest coverage interval (JCGM 101:2008, GUM Supplement 1, 7.7.2): of the intervals between sorted
    samples y_(r) and y_(r+q), q = round(P n), the shortest. Shorter than the percentile interval when r^ is
    skewed. */
    CV_PROP_RW Interval shortestInterval;
    /** Standard error of shortestInterval.lower: that of the sample quantile at the bound's rank (order
    statistics; an approximation that ignores the variability of the choice of r). */
    CV_PROP_RW double stderrShortestLower;
    CV_PROP_RW double stderrShortestUpper;  //!< standard error of shortestInterval.upper
    CV_PROP_RW double skewness;        //!< sample skewness m3 / m2^1.5 of r^
    CV_PROP_RW double stderrSkewness;  //!< its standard error (delta method with the sample moments up to 6)
    CV_PROP_RW Mat histogramCounts;    //!< 1 x B CV_32S: samples per bin (MeasurementPropagator::Params::histogramBins)
    CV_PROP_RW Mat histogramEdges;     //!< 1 x (B+1) CV_64F: bin edges, from the smallest to the largest sample
    CV_PROP_RW int numSamples;         //!< samples drawn
    CV_PROP_RW int numFailed;          //!< samples where triangulation failed or r was degenerate (not used)
    CV_PROP_RW Mat samples;            //!< (numSamples - numFailed) x 1 CV_64F, when Params::keepSamples
    /** PointSamplingPropagator: the check of its Gaussian points, the largest skewness of a point predicted from
    its bias (FunctionUncertainty::pointSkewness; 0 for the other methods). Against a 10^6-sample Monte Carlo the
    mean's error grows about as 0.25 pointSkewness^2 sigma: 0.03 sigma at 0.31, 0.05 at 0.45, 0.09 at 0.61 (see
    @ref stereo_uncertainty_methods_point_sampling). */
    CV_PROP_RW double pointSkewness;
    /** PointSamplingPropagator: pointSkewness is above PointSamplingPropagator::Params::maxPointSkewness (default
    0.4). The result is still returned with STATUS_OK (it is the best cheap estimate, far closer than the UT's),
    but its mean may be off by more than 0.05 sigma: check with Monte Carlo. false for the other methods. */
    CV_PROP_RW bool nonGaussianPoints;
};

/** @brief Estimates the error of a measurement r from the errors of the image points and of the calibration.

The M points are measured together: their image points are stacked (p^1, ..., p^M) with one covariance, and
with calibration error the points are correlated through k. Every method treats that stacked problem (eq. (11)
and the UT on the stacked vector of @cite Gorevoy2018), never M independent points.

One object = one propagator (which method estimates the points: LinearizationPropagator,
UnscentedPropagator or MonteCarloPropagator, with its parameters) and one #MeasurementAnalysis:
| propagator | ANALYSIS_MOMENTS | ANALYSIS_INTERVAL | ANALYSIS_ELLIPSOID |
| --- | --- | --- | --- |
| linearization | eq. (11), E[r] -+ z_P sigma_r | linearization + interval analysis | exact range, linearized points |
| unscented | eq. (14), E[r] -+ z_P sigma_r | UT + interval analysis (the paper's) | exact range, UT points |
| Monte Carlo | percentile and shortest intervals, histogram | (points' MC moments) | (points' MC moments) |

The propagator is used through ErrorPropagator::propagateFunction(), so any propagator works, a user's own
too (a method that reports samples gets the sample-based intervals of the Monte Carlo row). Its parameters are
used as they are: the intervals have this object's Params::probability (asked for in the call,
PropagationOptions), and MonteCarloPropagator::Params::probability and keepSamples apply to its point results
only.

**Thread safety.** Immutable after create(); estimate() may be called concurrently.
 */
class CV_EXPORTS_W MeasurementPropagator : public Algorithm
{
public:
    //! The analysis and its settings.
    struct CV_EXPORTS_W_SIMPLE Params
    {
        //! The defaults below.
        CV_WRAP Params()
            : analysis(ANALYSIS_MOMENTS), probability(0.9545), region(REGION_CIRCUMSCRIBED_BOX),
              decorrelation(DECORRELATION_SYMMETRIC), degreesOfFreedom(0), histogramBins(50), keepSamples(false)
        {}
        CV_PROP_RW int analysis;          //!< a #MeasurementAnalysis. Default ANALYSIS_MOMENTS.
        CV_PROP_RW double probability;    //!< P, in (0, 1). Default 0.9545 (the paper's, 2 sigma).
        CV_PROP_RW int region;            //!< a #MeasurementRegion for ANALYSIS_INTERVAL. Default REGION_CIRCUMSCRIBED_BOX.
        //! a #MeasurementDecorrelation for ANALYSIS_INTERVAL. Default DECORRELATION_SYMMETRIC.
        CV_PROP_RW int decorrelation;
        /** d of the chi2 quantile of the region (ANALYSIS_INTERVAL and ANALYSIS_ELLIPSOID): 0 (default) = the
        number of random dimensions of the points, the rank of Sigma_y (3M unless it is singular), which makes
        the ellipsoid a P region of the points. d = 1 gives a region whose ellipsoid range equals E[r] -+ z_P
        sigma_r when r is linear: an approximate P interval of r itself, not a bound. */
        CV_PROP_RW int degreesOfFreedom;
        CV_PROP_RW int histogramBins;     //!< Monte Carlo histogram bins, >= 1. Default 50.
        CV_PROP_RW bool keepSamples;      //!< Monte Carlo: keep the samples of r. Default false.
    };

    /** @param propagator how the points are estimated (any ErrorPropagator).
    @param params the analysis and its settings.
    @throws cv::Exception (StsNullPtr) for a null propagator, (StsOutOfRange) naming the field for a
    probability outside (0, 1), an unknown analysis or region, degreesOfFreedom < 0, histogramBins < 1. */
    CV_WRAP static Ptr<MeasurementPropagator> create(const Ptr<ErrorPropagator>& propagator,
                                                     const MeasurementPropagator::Params& params = MeasurementPropagator::Params());

    //! The parameters it was created with.
    CV_WRAP virtual MeasurementPropagator::Params getParams() const = 0;
    //! The propagator it was created with.
    CV_WRAP virtual Ptr<ErrorPropagator> getPropagator() const = 0;

    /** @brief The error of measurement r of M points.
    @param triangulator the algorithm T (model, cost, weights).
    @param measurement r.
    @param imagePoints the true image points, M x 2N (one world point per row, views in order), px.
    @param errors the image and calibration errors (InputErrors; per-point or stacked 2NM x 2NM image errors).
    @param truePoints optional M x 3 true world points (mm) for trueValue and the bias; default T(p-bar, k-bar).
    @throws cv::Exception (StsBadSize) naming `imagePoints` when the measurement does not take M points,
    (StsBadArg) naming `truePoints` when an entry is not finite or r is degenerate there (e.g. coincident points: a
    segment of zero length has no gradient and no meaningful interval), (StsNotImplemented) for ANALYSIS_INTERVAL with a measurement
    without Measurement::intervalValue(), and as ErrorPropagator::propagatePoints() for the other inputs.
    Failures of the data (triangulation, a degenerate sigma point) are a status.
     */
    CV_WRAP virtual MeasurementUncertainty estimate(const Ptr<Triangulator>& triangulator,
                                                    const Ptr<Measurement>& measurement, InputArray imagePoints,
                                                    const InputErrors& errors, InputArray truePoints = noArray()) const = 0;
};

/** @brief The error of a measurement in one call: MeasurementPropagator::create(propagator, params)->estimate(...)
with params.probability = probability and params.analysis = analysis.
@sa MeasurementPropagator */
CV_EXPORTS_W MeasurementUncertainty estimateMeasurementUncertainty(const Ptr<ErrorPropagator>& propagator,
                                                                   const Ptr<Triangulator>& triangulator,
                                                                   const Ptr<Measurement>& measurement,
                                                                   InputArray imagePoints, const InputErrors& errors,
                                                                   InputArray truePoints = noArray(),
                                                                   double probability = 0.9545,
                                                                   int analysis = ANALYSIS_MOMENTS);

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_MEASUREMENTS_HPP
