// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREO_UNCERTAINTY_DESIGN_HPP
#define OPENCV_STEREO_UNCERTAINTY_DESIGN_HPP

#include <vector>

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty/models.hpp"
#include "opencv2/stereo_uncertainty/propagation.hpp"

namespace cv {
namespace stereo_uncertainty {

//! @addtogroup stereo_uncertainty_design
//! @{

/** @brief A stereoscopic system described by its design parameters (the *design variables*), from which the
module's image formation model is built: the "stage of system design" of @cite Gorevoy2018.

A design is a named vector of variables (variableNames(), in the units of variableUnits(): mm, rad, px or 1
for a dimensionless number) plus the limit of its envelope (the rig's width or the probe's diameter). Every
design of a kind has the same variables and produces a model with the same calibration parameter vector k, so
a calibration covariance Sigma_k given for one design applies to all (InputErrors::paramCov).

**Thread safety.** Immutable after create(); the const methods may be called concurrently.
 */
class CV_EXPORTS_W SystemDesign : public Algorithm
{
public:
    //! Names of the design variables, in order (e.g. "baseline", "toe_in").
    CV_WRAP virtual std::vector<String> variableNames() const = 0;
    //! Unit of each variable, in order: "mm", "rad", "px" or "1" (dimensionless).
    CV_WRAP virtual std::vector<String> variableUnits() const = 0;
    /** Whether a variable may be varied continuously by DesignOptimizer. The image size (whole pixels) may be
    set, not varied. */
    CV_WRAP virtual bool isContinuous(int index) const = 0;
    //! The variables' values, numVariables x 1 CV_64F, in variableNames() order and units.
    CV_WRAP virtual void getVariables(OutputArray values) const = 0;
    /** @brief A design equal to this one except for its variables.
    @param values one value per variable (any 1-channel shape), in variableNames() order and units.
    @throws cv::Exception (StsBadArg) naming the variable for a wrong count, a non-finite value, or a value
    outside the variable's domain (e.g. a baseline <= 0, a glass index < 1, an image size that is not a
    positive whole number of pixels).
     */
    CV_WRAP virtual Ptr<SystemDesign> withVariables(InputArray values) const = 0;
    /** @brief The index of a variable in variableNames().
    @throws cv::Exception (StsBadArg) listing the accepted names when there is no such variable. */
    CV_WRAP int variableIndex(const String& name) const;
    /** @brief The image formation model of this design.
    @throws cv::Exception (StsBadArg) when the variables, valid one by one, do not make a system (e.g. a prism
    whose front faces do not lie in front of its back face, or whose faces are not in the field).
     */
    CV_WRAP virtual Ptr<ImageFormationModel> createModel() const = 0;
    //! What the envelope measures: "rig_width" or "probe_diameter".
    CV_WRAP virtual String envelopeName() const = 0;
    //! The largest envelope the user accepts, mm; 0 = no limit.
    CV_WRAP virtual double maxEnvelope() const = 0;
    /** @brief The envelope the system needs to measure these world points, mm (see each design for its
    definition).
    @param model the design's model (createModel()).
    @param worldPoints K x 3 points (world frame, mm), each seen by every view (points that are not are
    ignored).
    @throws cv::Exception (StsBadArg) naming the entry when a coordinate is NaN or infinite.
     */
    CV_WRAP virtual double envelopeSize(const Ptr<ImageFormationModel>& model, InputArray worldPoints) const = 0;
};

/** @brief A two-camera rig of identical pinhole cameras with radial distortion, described by its design
parameters; the built-in "paper-rig" is the default design.

**Geometry.** Camera 1 (view 0) is the world frame (as for a cv::stereoCalibrate rig): x right, y down, z along
its optical axis. Camera 2's projection centre is at (baseline, 0, 0) and camera 2 is turned about its y axis by
toe_in towards camera 1 (its optical axis is (-sin toe_in, 0, cos toe_in) in camera 1's frame; the two axes
cross at z = baseline / tan toe_in): R = [cos a, 0, sin a; 0, 1, 0; -sin a, 0, cos a], T = -R (baseline, 0, 0).
Both cameras have fx = fy = focal_length / pixel_pitch, the principal point at (image_width / 2,
image_height / 2) px, no skew, and the distortion (k1, k2, 0, 0, k3) in OpenCV's order.

**Variables** (variableNames(), with the default, the paper's rig):
| name | unit | default | |
| --- | --- | --- | --- |
| baseline | mm | 200 | distance between the projection centres, > 0 |
| toe_in | rad | 0.1 | convergence angle of camera 2 towards camera 1, in (-pi/2, pi/2) |
| focal_length | mm | 25 | > 0 |
| pixel_pitch | mm | 0.006 | > 0 |
| image_width | px | 1600 | positive whole number; not continuous |
| image_height | px | 1200 | positive whole number; not continuous |
| k1, k2, k3 | 1 | 0.1, 0, 0 | radial distortion |

**Envelope**: the rig's width, baseline + housingWidth (mm), limited by maxWidth.
 */
class CV_EXPORTS_W RigDesign : public SystemDesign
{
public:
    //! The design parameters. The defaults are the paper's rig (builtinModel("paper-rig")).
    struct CV_EXPORTS_W_SIMPLE Params
    {
        //! The paper's rig, no width limit.
        CV_WRAP Params();
        CV_PROP_RW double baseline;     //!< mm. Default 200.
        CV_PROP_RW double toeIn;        //!< rad. Default 0.1.
        CV_PROP_RW double focalLength;  //!< mm. Default 25.
        CV_PROP_RW double pixelPitch;   //!< mm. Default 0.006 (6 um).
        CV_PROP_RW Size imageSize;      //!< px. Default 1600 x 1200.
        CV_PROP_RW double k1;           //!< radial distortion. Default 0.1.
        CV_PROP_RW double k2;           //!< Default 0.
        CV_PROP_RW double k3;           //!< Default 0.
        /** The width of the rig beyond its baseline (half a camera housing on each side), mm, >= 0:
        rig width = baseline + housingWidth. Default 0. */
        CV_PROP_RW double housingWidth;
        //! The largest rig width accepted, mm; 0 (default) = no limit.
        CV_PROP_RW double maxWidth;
    };
    /** @throws cv::Exception (StsBadArg) naming the field as withVariables(), or for housingWidth < 0 or
    maxWidth < 0. */
    CV_WRAP static Ptr<RigDesign> create(const RigDesign::Params& params = RigDesign::Params());
    //! The parameters.
    CV_WRAP virtual RigDesign::Params getParams() const = 0;
};

/** @brief The single-sensor biprism endoscope (PrismModel) described by its design parameters; the built-in
"paper-endoscope" (the canonical endoscope of PrismModel) is the default design.

**Geometry** (lens frame = world frame: x right, y down, z along the optical axis, origin at the projection
centre). The sensor of image_width x image_height px, split at u_split = image_width / 2, looks through a lens
with fx = fy = focal_length / pixel_pitch, principal point (image_width / 2, image_height / 2) px and the inverse
radial distortion (k1, k2). The biprism has a flat back face, the plane z = plane1_z shared by both views, and
two front faces that meet at the ridge (0, 0, ridge_z) and are tilted by prism_angle from the plane
perpendicular to the axis: view 0's face has the normal (-sin a, 0, cos a), view 1's (sin a, 0, cos a)
(a = prism_angle; the apex angle of the prism is pi - 2 a). The glass has the index glass_index.

**Variables** (variableNames(), with the default, the canonical endoscope):
| name | unit | default | |
| --- | --- | --- | --- |
| prism_angle | rad | 38 deg = 0.6632 | tilt of each front face, in (0, pi/2) |
| glass_index | 1 | 1.5168 | N-BK7, >= 1 |
| plane1_z | mm | 0.8 | the back face, > 0 |
| ridge_z | mm | 2.3 | the ridge of the front faces, > plane1_z |
| focal_length | mm | 1.274 | > 0 |
| pixel_pitch | mm | 0.0014 | > 0 (1.4 um: fx = 910 px) |
| image_width | px | 1920 | positive even number; not continuous |
| image_height | px | 1080 | positive whole number; not continuous |
| k1, k2 | 1 | 0.05, 0 | inverse radial distortion |

**Envelope**: the probe diameter the prism needs, 2 max |(c_x, c_y)| over the exit points c of the rays (on
the front faces) that image the given world points in either view, limited by maxDiameter. A ray that would
leave the prism through the other view's front face (its exit point on the wrong side of the ridge, x > 0 for
view 0, x < 0 for view 1) does not image the point: evaluateDesign() counts such a point as not visible.
 */
class CV_EXPORTS_W EndoscopeDesign : public SystemDesign
{
public:
    //! The design parameters. The defaults are the canonical endoscope (builtinModel("paper-endoscope")).
    struct CV_EXPORTS_W_SIMPLE Params
    {
        //! The canonical endoscope, no diameter limit.
        CV_WRAP Params();
        CV_PROP_RW double prismAngle;   //!< rad. Default 38 deg.
        CV_PROP_RW double glassIndex;   //!< Default 1.5168.
        CV_PROP_RW double plane1Z;      //!< mm. Default 0.8.
        CV_PROP_RW double ridgeZ;       //!< mm. Default 2.3.
        CV_PROP_RW double focalLength;  //!< mm. Default 1.274.
        CV_PROP_RW double pixelPitch;   //!< mm. Default 0.0014.
        CV_PROP_RW Size imageSize;      //!< px. Default 1920 x 1080.
        CV_PROP_RW double k1;           //!< Default 0.05.
        CV_PROP_RW double k2;           //!< Default 0.
        //! The largest probe diameter accepted, mm; 0 (default) = no limit.
        CV_PROP_RW double maxDiameter;
    };
    //! @throws cv::Exception (StsBadArg) naming the field as withVariables(), or for maxDiameter < 0.
    CV_WRAP static Ptr<EndoscopeDesign> create(const EndoscopeDesign::Params& params = EndoscopeDesign::Params());
    //! The parameters.
    CV_WRAP virtual EndoscopeDesign::Params getParams() const = 0;
};

/** @brief The points of a box-shaped working volume on a regular grid, K x 3 CV_64F (world frame, mm).
@param lower the box's lower corner (x, y, z), mm.
@param upper the upper corner, mm (a coordinate with lower = upper is a single value).
@param counts points per axis (nx, ny, nz), each >= 1: the values of an axis are evenly spaced from lower to
upper inclusive; a count of 1 gives the middle (lower + upper) / 2. Points are ordered z-major, then y, then x
(row = (iz * ny + iy) * nx + ix).
@throws cv::Exception (StsBadArg) for a non-finite corner, upper < lower, a count < 1, a count > 1 on an axis
with lower = upper, or more than 10^6 points.
 */
CV_EXPORTS_W Mat workingVolumeGrid(const Vec3d& lower, const Vec3d& upper, const Vec3i& counts);

//! The per-point quantity of a design criterion.
enum DesignQuantity
{
    DESIGN_SIGMA_Z = 0,   //!< sigma_z of the triangulated point, mm
    DESIGN_SIGMA_3D = 1,  //!< sqrt(trace Sigma_x): the RMS length of the 3D error vector, mm
    /** the half-width (upper - lower) / 2 of the interval of probability DesignCriterion::probability of the length
    of a test segment centred at the point (DesignCriterion::segmentLength, segmentDirection), mm */
    DESIGN_SEGMENT_INTERVAL = 2
};

//! How the per-point quantities of the working volume make one number.
enum DesignStatistic
{
    DESIGN_MAXIMUM = 0,        //!< the largest over the working volume
    /** the 95th percentile over the working volume's points (linear interpolation between the order statistics
    at rank 0.95 (K - 1), as numpy.percentile) */
    DESIGN_PERCENTILE_95 = 1
};

/** @brief What a design is judged by: a per-point quantity over a working volume, reduced by a statistic.

The quantity of every point of the working volume is estimated from the image errors (and the calibration
errors, if given) by the propagator of `method`, in parallel over the points (cv::parallel_for_).
**Linearization** is the default: it costs a fifth of the UT per point (about 50 us vs 250 us on the paper's
systems on this project's machine), is deterministic and smooth in the design variables (which the simplex
optimizer needs), and for points it agrees with the UT and Monte Carlo to better than 1% (Fig. 6 of
@cite Gorevoy2018 and this module's reproduction; e.g. sigma_z 0.24190 vs 0.24203 mm at (1, 0.5, 25) mm on the
endoscope at sigma_p = 0.3 px). Choose METHOD_UNSCENTED for a segment criterion on a strongly non-linear
system (the endoscope's x-segments, where linearization's sigma is 15% off, see the reproduction).
 */
struct CV_EXPORTS_W_SIMPLE DesignCriterion
{
    //! max sigma_z by linearization; a 10 mm x-segment and P = 0.9545 for DESIGN_SEGMENT_INTERVAL.
    CV_WRAP DesignCriterion()
        : quantity(DESIGN_SIGMA_Z), statistic(DESIGN_MAXIMUM), segmentLength(10), segmentDirection(1, 0, 0),
          probability(0.9545), method(METHOD_LINEARIZATION)
    {}
    CV_PROP_RW int quantity;           //!< a #DesignQuantity. Default DESIGN_SIGMA_Z.
    CV_PROP_RW int statistic;          //!< a #DesignStatistic. Default DESIGN_MAXIMUM.
    CV_PROP_RW double segmentLength;   //!< DESIGN_SEGMENT_INTERVAL: the test segment's length, mm, > 0. Default 10.
    //! DESIGN_SEGMENT_INTERVAL: its direction (world frame, normalized here). Default (1, 0, 0).
    CV_PROP_RW Vec3d segmentDirection;
    CV_PROP_RW double probability;     //!< DESIGN_SEGMENT_INTERVAL: P of the interval, in (0, 1). Default 0.9545.
    //! METHOD_LINEARIZATION (default) or METHOD_UNSCENTED (default parameters).
    CV_PROP_RW int method;
};

//! Why a design cannot be used: the bits of DesignEvaluation::violations.
enum DesignViolation
{
    DESIGN_FEASIBLE = 0,                    //!< no violation
    //! a point of the working volume is not seen by every view inside its image
    DESIGN_NOT_VISIBLE = 1,
    //! a point of the working volume could only be seen through a ray totally reflected in the prism
    DESIGN_TOTAL_INTERNAL_REFLECTION = 2,
    DESIGN_ENVELOPE = 4,                    //!< the envelope (rig width, probe diameter) exceeds its limit
    DESIGN_INVALID_GEOMETRY = 8,            //!< the variables make no system (SystemDesign::createModel() throws)
    //! the quantity could not be estimated at a visible point (e.g. parallel rays)
    DESIGN_ESTIMATE_FAILED = 16
};

/** @brief Comma-separated names of the violation bits ("not_visible", "total_internal_reflection",
"envelope", "invalid_geometry", "estimate_failed"), or "feasible" for 0. */
CV_EXPORTS_W String designViolationNames(int violations);

//! @brief A design judged by a criterion over a working volume.
struct CV_EXPORTS_W_SIMPLE DesignEvaluation
{
    CV_WRAP DesignEvaluation() : value(0), violations(DESIGN_FEASIBLE), violation(0), envelope(0) {}
    //! The criterion, mm (valid when violations == DESIGN_FEASIBLE).
    CV_PROP_RW double value;
    //! #DesignViolation bits; DESIGN_FEASIBLE (0) when the design can be used.
    CV_PROP_RW int violations;
    /** How far the design is from feasible, >= 0 (0 when feasible): the mean over the points of 1 for a point not
    seen by some view (or whose estimate failed) or, for a point whose pixel lies outside an image, the distance
    outside divided by the image diagonal (at most 1); plus the relative excess of the envelope over its limit;
    2 for an invalid geometry. DesignOptimizer's penalty grows with it. */
    CV_PROP_RW double violation;
    //! The first violation in words, naming the point and the view (empty when feasible).
    CV_PROP_RW String reason;
    //! The envelope the system needs for the working volume, mm (SystemDesign::envelopeSize()).
    CV_PROP_RW double envelope;
    //! K x 1 CV_64F: the quantity at every point of the working volume, mm (NaN where it was not computed).
    CV_PROP_RW Mat pointValues;
    /** K x 1 CV_32S: a #Status per point, STATUS_OK when the point (both ends of its segment) is seen by every
    view inside its image and its quantity was estimated. */
    CV_PROP_RW Mat pointStatus;
    //! The points value depends on (the maximum's, or the two order statistics of the percentile).
    CV_PROP_RW std::vector<int> criticalPoints;
    //! value = sum of criticalWeights[i] * pointValues[criticalPoints[i]].
    CV_PROP_RW std::vector<double> criticalWeights;
};

/** @brief Judges a design by a criterion over a working volume.
@param design the system.
@param volumePoints the working volume, K x 3 (world frame, mm; see workingVolumeGrid()).
@param criterion the quantity, the statistic and the method.
@param errors the image errors (InputErrors::imagePointCov, which also weights the triangulation; default
sigma_p = 1 px) and optionally the calibration errors (paramCov in the model's paramNames() order).
@return the evaluation; an unusable design is a value (DesignEvaluation::violations), not an exception.
@throws cv::Exception for a null design, an empty or malformed volume, invalid criterion fields (naming the
field) or errors of the wrong size for the design's model.
 */
CV_EXPORTS_W DesignEvaluation evaluateDesign(const Ptr<SystemDesign>& design, InputArray volumePoints,
                                             const DesignCriterion& criterion, const InputErrors& errors);

//! @brief The Monte Carlo check of a design's criterion: the prediction beside Monte Carlo at the critical points.
struct CV_EXPORTS_W_SIMPLE DesignMonteCarloCheck
{
    CV_WRAP DesignMonteCarloCheck()
        : status(STATUS_OK), predicted(0), monteCarlo(0), stderrMonteCarlo(0), tolerance(0), agrees(false),
          numSamples(0), numFailed(0)
    {}
    CV_PROP_RW int status;               //!< STATUS_OK, or why Monte Carlo failed (the design is infeasible: STATUS_INVALID_INPUT)
    CV_PROP_RW double predicted;         //!< the criterion as evaluateDesign() predicts it, mm
    CV_PROP_RW double monteCarlo;        //!< the same statistic of Monte Carlo's quantities at the critical points, mm
    CV_PROP_RW double stderrMonteCarlo;  //!< its Monte Carlo standard error, mm
    //! 0.02 predicted + 4 stderrMonteCarlo: the agreement expected of a prediction good to 2%
    CV_PROP_RW double tolerance;
    CV_PROP_RW bool agrees;              //!< |monteCarlo - predicted| <= tolerance
    CV_PROP_RW std::vector<int> points;  //!< the critical points checked (indices into the working volume)
    CV_PROP_RW int numSamples;           //!< samples per point
    CV_PROP_RW int numFailed;            //!< failed samples, all points together
};

/** @brief Checks a design's predicted criterion by Monte Carlo.

The criterion's value depends on its critical points only (DesignEvaluation::criticalPoints: the point of the
maximum, or the two order statistics of the percentile); each is simulated by MonteCarloPropagator with
`params` (the seed of point i is params.seed + i, so the points' draws are independent) and the statistic's
weights are applied to the Monte Carlo quantities. The standard error is that of sigma (MonteCarloStatistics::
stderrSigma) for DESIGN_SIGMA_Z, the delta-method one of sqrt(mean |x - mean|^2) for DESIGN_SIGMA_3D, and
sqrt(se_lower^2 + se_upper^2) / 2 of the percentile interval's bounds for DESIGN_SEGMENT_INTERVAL (Monte Carlo
gives the percentile interval, the prediction E[r] -+ z sigma: a skewed length makes them differ).
@param design the system.
@param volumePoints the working volume, as for evaluateDesign().
@param criterion the criterion, as for evaluateDesign().
@param errors the errors, as for evaluateDesign().
@param params the simulation (numSamples, seed; probability and keepSamples are set by this function).
 */
CV_EXPORTS_W DesignMonteCarloCheck checkDesignByMonteCarlo(const Ptr<SystemDesign>& design, InputArray volumePoints,
                                                           const DesignCriterion& criterion, const InputErrors& errors,
                                                           const MonteCarloPropagator::Params& params = MonteCarloPropagator::Params());

/** @brief What to optimize: the varied variables and their bounds, the working volume, the criterion and the
errors. The other variables keep the start design's values. */
struct CV_EXPORTS_W_SIMPLE DesignProblem
{
    CV_WRAP DesignProblem() {}
    CV_PROP_RW Ptr<SystemDesign> start;         //!< the starting design (also the "before" of the result)
    CV_PROP_RW std::vector<String> variables;  //!< the names of the varied variables (continuous ones)
    CV_PROP_RW std::vector<double> lower;       //!< their lower bounds, in the variables' units
    CV_PROP_RW std::vector<double> upper;       //!< their upper bounds (> lower)
    CV_PROP_RW Mat volumePoints;                //!< K x 3, world frame, mm
    CV_PROP_RW DesignCriterion criterion;       //!< what is minimized
    CV_PROP_RW InputErrors errors;              //!< the image (and calibration) errors
};

//! @brief The outcome of a design optimization (or grid search).
struct CV_EXPORTS_W_SIMPLE DesignResult
{
    CV_WRAP DesignResult() : feasible(false), numEvaluations(0) {}
    //! True when a feasible design was found; otherwise message says why and the fields below are the start's.
    CV_PROP_RW bool feasible;
    CV_PROP_RW String message;                //!< why no feasible design was found (empty when feasible)
    CV_PROP_RW Ptr<SystemDesign> design;      //!< the best design found
    CV_PROP_RW std::vector<double> values;    //!< its varied variables, DesignProblem::variables order
    CV_PROP_RW DesignEvaluation before;       //!< the start design's evaluation
    CV_PROP_RW DesignEvaluation after;        //!< the best design's evaluation
    /** The constraints the optimum lies on: "NAME>=LO" / "NAME<=HI" for a variable at a bound (within 1e-3 of its
    range), and the #DesignViolation names ("not_visible", ...) of the constraints that a step of the sensitivity
    (1e-3 of the range) in some variable crosses. */
    CV_PROP_RW std::vector<String> activeConstraints;
    /** d criterion / d variable at the optimum, mm per the variable's unit (central differences with steps of
    1e-3 of the range, one-sided at a bound or an active constraint; NaN when neither side is feasible). */
    CV_PROP_RW std::vector<double> sensitivities;
    CV_PROP_RW int numEvaluations;            //!< evaluateDesign() calls (starts, simplex, sensitivities)
};

/** @brief Bounded minimization of a design criterion with OpenCV's own cv::DownhillSolver (Nelder-Mead), from
several starts.

**Algorithm.**
1. The start design (clamped into the bounds) and Params::numStarts - 1 points of a Halton sequence in the
   box are evaluated (evaluateDesign()). If none is feasible, a lattice of 5 values per varied variable is
   tried; if that has no feasible design either, the result is infeasible and DesignResult::message says why
   (the violations found, e.g. "the working volume is not seen by every view (...) at all 29 designs tried").
2. **Bounds by a transform** (as MINUIT's bounded parameters): the simplex moves in unbounded t with
   x = lo + (hi - lo)(1 + sin t)/2, so every trial design is inside the box and a bound can be reached
   (sin t = +-1) without a penalty.
3. **Constraints by a penalty** (visibility, total internal reflection, the envelope, an invalid geometry):
   the minimized function is f(x) / f0 for a feasible design (f0 the criterion of the best start, so the
   simplex' tolerance is relative) and 10^3 (1 + DesignEvaluation::violation) for an infeasible one: larger than
   any feasible value of interest, and decreasing towards the feasible region, so the simplex is pushed back
   across the boundary.
4. cv::DownhillSolver from each feasible start (initial simplex 0.6 in t, i.e. about a quarter of each range),
   then once more from the best point found with a tenth of that step; each run stops at
   Params::criteria (maxCount evaluations, or a simplex whose spread in t or in f / f0 is below epsilon).
5. At the best design, the sensitivities (DesignResult::sensitivities) and the active constraints.

The result does not depend on the number of threads (the volume is evaluated in parallel, point by point).
**Thread safety.** Immutable after create(); the const methods may be called concurrently.
 */
class CV_EXPORTS_W DesignOptimizer : public Algorithm
{
public:
    //! The number of starts and the simplex' stopping rule.
    struct CV_EXPORTS_W_SIMPLE Params
    {
        //! The defaults below.
        CV_WRAP Params();
        CV_PROP_RW int numStarts;  //!< starts of the simplex (the start design + Halton points), >= 1. Default 3.
        /** Per simplex run: maxCount evaluations, epsilon the spread of the simplex (in t, rad, and in the
        normalized criterion) at which it stops. Default (MAX_ITER + EPS, 40, 1e-4). */
        CV_PROP_RW TermCriteria criteria;
    };
    //! @throws cv::Exception (StsOutOfRange) for numStarts < 1 or criteria without a positive maxCount and epsilon.
    CV_WRAP static Ptr<DesignOptimizer> create(const DesignOptimizer::Params& params = DesignOptimizer::Params());
    //! The parameters.
    CV_WRAP virtual DesignOptimizer::Params getParams() const = 0;

    /** @brief Minimizes the criterion over the varied variables within their bounds.
    @throws cv::Exception (StsBadArg) naming the variable for an unknown, repeated or non-continuous variable,
    bounds that are not finite or inverted (lower >= upper); and as evaluateDesign() for the other fields.
     */
    CV_WRAP virtual DesignResult optimize(const DesignProblem& problem) const = 0;

    /** @brief The exhaustive search of a regular grid: counts[i] values of variable i evenly spaced from its
    lower to its upper bound inclusive; the best feasible grid design.
    @param problem as for optimize().
    @param counts values per varied variable, each >= 2.
    @param gridValues optional output: the criterion at every grid design (NaN where infeasible), a
    counts[0] x counts[1] x ... CV_64F array (2-D for two variables: rows = the first variable).
    @return the best grid design as DesignResult (sensitivities and activeConstraints left empty).
     */
    CV_WRAP virtual DesignResult gridSearch(const DesignProblem& problem, const std::vector<int>& counts,
                                            OutputArray gridValues = noArray()) const = 0;
};

//! @}

}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_DESIGN_HPP
