// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The design criteria: a per-point quantity over a working volume (in parallel), its statistic, the
// constraints of a design, and the Monte Carlo check of a design's criterion.
#include "precomp.hpp"
#include "opencv2/stereo_uncertainty/design.hpp"
#include "opencv2/stereo_uncertainty/measurements.hpp"
#include "array_utils.hpp"
#include "design_internal.hpp"
#include "point_set_problem.hpp"

#include <limits>
#include <numeric>

namespace cv {
namespace stereo_uncertainty {

Mat workingVolumeGrid(const Vec3d& lower, const Vec3d& upper, const Vec3i& counts)
{
    static const char* const axis = "xyz";
    double total = 1;
    for (int a = 0; a < 3; ++a)
    {
        if (!std::isfinite(lower[a]) || !std::isfinite(upper[a]))
            CV_Error(Error::StsBadArg, format("workingVolumeGrid: the %c range [%g, %g] must be finite", axis[a], lower[a], upper[a]));
        if (upper[a] < lower[a])
            CV_Error(Error::StsBadArg, format("workingVolumeGrid: the %c range is inverted: upper %g < lower %g", axis[a],
                                              upper[a], lower[a]));
        if (counts[a] < 1)
            CV_Error(Error::StsBadArg, format("workingVolumeGrid: counts[%d] (%c) must be >= 1, got %d", a, axis[a], counts[a]));
        if (counts[a] > 1 && upper[a] == lower[a])
            CV_Error(Error::StsBadArg, format("workingVolumeGrid: counts[%d] (%c) must be 1 for the single value %g, got %d", a,
                                              axis[a], lower[a], counts[a]));
        total *= counts[a];
    }
    if (total > 1e6)
        CV_Error(Error::StsBadArg, format("workingVolumeGrid: %g points is more than 10^6", total));
    Mat P((int)total, 3, CV_64F);
    int row = 0;
    auto value = [&](int a, int i) {
        return counts[a] == 1 ? 0.5 * (lower[a] + upper[a]) : lower[a] + (upper[a] - lower[a]) * i / (counts[a] - 1);
    };
    for (int iz = 0; iz < counts[2]; ++iz)
        for (int iy = 0; iy < counts[1]; ++iy)
            for (int ix = 0; ix < counts[0]; ++ix, ++row)
            {
                P.at<double>(row, 0) = value(0, ix);
                P.at<double>(row, 1) = value(1, iy);
                P.at<double>(row, 2) = value(2, iz);
            }
    return P;
}

String designViolationNames(int violations)
{
    static const struct { int bit; const char* name; } names[] = {
        {DESIGN_NOT_VISIBLE, "not_visible"},         {DESIGN_TOTAL_INTERNAL_REFLECTION, "total_internal_reflection"},
        {DESIGN_ENVELOPE, "envelope"},               {DESIGN_INVALID_GEOMETRY, "invalid_geometry"},
        {DESIGN_ESTIMATE_FAILED, "estimate_failed"}};
    if (violations == DESIGN_FEASIBLE)
        return "feasible";
    String s;
    for (const auto& n : names)
        if (violations & n.bit)
            s += (s.empty() ? "" : ",") + String(n.name);
    return s;
}

namespace detail {

DesignSetup::DesignSetup(const Ptr<SystemDesign>& design_, InputArray volumePoints, const DesignCriterion& criterion_,
                         const InputErrors& errors_)
    : design(design_), criterion(criterion_), errors(errors_)
{
    if (!design)
        CV_Error(Error::StsNullPtr, "design must not be null");
    volume = toPointMatrix(volumePoints, 3, "volumePoints");
    if (volume.rows < 1)
        CV_Error(Error::StsBadSize, "volumePoints must hold at least one point (K x 3, mm)");
    checkFinite(volume, "volumePoints");
    const DesignCriterion& c = criterion;
    if (c.quantity != DESIGN_SIGMA_Z && c.quantity != DESIGN_SIGMA_3D && c.quantity != DESIGN_SEGMENT_INTERVAL)
        CV_Error(Error::StsOutOfRange, format("criterion.quantity must be a DesignQuantity (0, 1 or 2), got %d", c.quantity));
    if (c.statistic != DESIGN_MAXIMUM && c.statistic != DESIGN_PERCENTILE_95)
        CV_Error(Error::StsOutOfRange, format("criterion.statistic must be a DesignStatistic (0 or 1), got %d", c.statistic));
    if (c.method != METHOD_LINEARIZATION && c.method != METHOD_UNSCENTED)
        CV_Error(Error::StsOutOfRange, format("criterion.method must be METHOD_LINEARIZATION (0) or METHOD_UNSCENTED (1), "
                                              "got %d", c.method));
    if (c.quantity == DESIGN_SEGMENT_INTERVAL)
    {
        if (!(std::isfinite(c.segmentLength) && c.segmentLength > 0))
            CV_Error(Error::StsOutOfRange, format("criterion.segmentLength must be positive (mm), got %g", c.segmentLength));
        const double n = cv::norm(c.segmentDirection);
        if (!(std::isfinite(n) && n > 0))
            CV_Error(Error::StsOutOfRange, "criterion.segmentDirection must be a finite non-zero vector");
        if (!(c.probability > 0 && c.probability < 1))
            CV_Error(Error::StsOutOfRange, format("criterion.probability must be in (0, 1), got %g", c.probability));
        halfSegment = (0.5 * c.segmentLength / n) * c.segmentDirection;
    }
    propagator = createErrorPropagator(c.method);
    if (c.quantity == DESIGN_SEGMENT_INTERVAL)
    {
        MeasurementPropagator::Params mp;
        mp.probability = c.probability;
        measurementPropagator = MeasurementPropagator::create(propagator, mp);
        segment = SegmentLength::create();
    }
}

namespace {

//! How far a pixel lies outside [-0.5, w - 0.5] x [-0.5, h - 0.5], px.
double distanceOutside(const Size& size, const Vec2d& q)
{
    const double dx = std::max({-0.5 - q[0], q[0] - (size.width - 0.5), 0.0});
    const double dy = std::max({-0.5 - q[1], q[1] - (size.height - 0.5), 0.0});
    return std::hypot(dx, dy);
}

String pointText(int j, const Vec3d& x) { return format("point %d (%g, %g, %g) mm", j, x[0], x[1], x[2]); }

String notSeenText(int status, int view, const Vec2d& q)
{
    switch (status)
    {
    case STATUS_OUTSIDE_IMAGE: return format("is outside the image of view%d (pixel (%.1f, %.1f))", view, q[0], q[1]);
    case STATUS_BEHIND_VIEW: return format("is behind view%d", view);
    case STATUS_WRONG_CHANNEL: return format("is imaged by the other channel only, not by view%d", view);
    case STATUS_TOTAL_INTERNAL_REFLECTION:
        return format("is seen by view%d only through a ray totally reflected in the prism", view);
    default: return format("is not imaged by view%d (%s)", view, statusName(status).c_str());
    }
}

//! Adds a violation to e; the first one gives the reason.
void addViolation(DesignEvaluation& e, int bit, double amount, const String& reason)
{
    if (bit == DESIGN_FEASIBLE)
        return;
    if (e.violations == DESIGN_FEASIBLE)
        e.reason = reason;
    e.violations |= bit;
    e.violation += amount;
}

/** The used field: in each view, the bounding box of the pixels through which the working volume is seen,
sampled on a kFieldSamples x kFieldSamples grid of pixels, every one of which must image something: a pixel
that is totally reflected (a hole in the image of the volume) is DESIGN_TOTAL_INTERNAL_REFLECTION, any other
back-projection failure (a fold of the distortion, a ray missing a prism face) DESIGN_NOT_VISIBLE. Each adds the
fraction of failing samples to the violation. */
const int kFieldSamples = 9;

void usedField(const ImageFormationModel& model, const Mat& pixels, int M, DesignEvaluation& e)
{
    const int N = model.numViews();
    for (int view = 0; view < N; ++view)
    {
        double umin = HUGE_VAL, umax = -HUGE_VAL, vmin = HUGE_VAL, vmax = -HUGE_VAL;
        for (int j = 0; j < pixels.rows; ++j)
            for (int m = 0; m < M; ++m)
            {
                const double u = pixels.at<double>(j, 2 * (view * M + m)), v = pixels.at<double>(j, 2 * (view * M + m) + 1);
                if (std::isnan(u))
                    continue;
                umin = std::min(umin, u);
                umax = std::max(umax, u);
                vmin = std::min(vmin, v);
                vmax = std::max(vmax, v);
            }
        if (!(umin <= umax))
            continue;  // the view sees no point: already a violation
        int failed = 0;
        for (int a = 0; a < kFieldSamples; ++a)
            for (int b = 0; b < kFieldSamples; ++b)
            {
                const Vec2d q(umin + (umax - umin) * a / (kFieldSamples - 1), vmin + (vmax - vmin) * b / (kFieldSamples - 1));
                Ray ray;
                const int st = model.backprojectPoint(view, q, ray);
                if (st == STATUS_OK)
                    continue;
                ++failed;
                const int bit = st == STATUS_TOTAL_INTERNAL_REFLECTION ? DESIGN_TOTAL_INTERNAL_REFLECTION : DESIGN_NOT_VISIBLE;
                addViolation(e, bit, 0, bit == DESIGN_TOTAL_INTERNAL_REFLECTION
                             ? format("total internal reflection over the used field: pixel (%.1f, %.1f) of view%d, "
                                      "inside the field the working volume is seen through, is totally reflected",
                                      q[0], q[1], view)
                             : format("the working volume is not seen by every view: pixel (%.1f, %.1f) of view%d, "
                                      "inside the field it is seen through, images nothing (%s)",
                                      q[0], q[1], view, statusName(st).c_str()));
            }
        e.violation += (double)failed / (kFieldSamples * kFieldSamples);
    }
}

}  // namespace

int modelFailure(const cv::Exception& e)
{
    // PrismModel::create() rejects a geometry whose central ray of a view is totally reflected (see its @throws).
    return e.err.find("totally internally reflected") != String::npos ? DESIGN_TOTAL_INTERNAL_REFLECTION
                                                                       : DESIGN_INVALID_GEOMETRY;
}

Vec3d DesignSetup::volumePoint(int j) const
{
    return Vec3d(volume.at<double>(j, 0), volume.at<double>(j, 1), volume.at<double>(j, 2));
}

Mat DesignSetup::segmentEnds(int j) const
{
    const Vec3d a = volumePoint(j) - halfSegment, b = volumePoint(j) + halfSegment;
    return (Mat_<double>(2, 3) << a[0], a[1], a[2], b[0], b[1], b[2]);
}

DesignEvaluation DesignSetup::evaluate(const Ptr<SystemDesign>& d) const
{
    DesignEvaluation e;
    const int K = volume.rows;
    e.pointValues = Mat(K, 1, CV_64F, Scalar(std::numeric_limits<double>::quiet_NaN()));
    e.pointStatus = Mat(K, 1, CV_32S, Scalar(STATUS_INVALID_INPUT));
    e.value = std::numeric_limits<double>::quiet_NaN();
    Ptr<ImageFormationModel> model;
    try
    {
        model = d->createModel();
    }
    catch (const cv::Exception& ex)
    {
        e.violations = modelFailure(ex);
        e.violation = 2;
        e.reason = (e.violations == DESIGN_TOTAL_INTERNAL_REFLECTION ? "total internal reflection: " : "invalid geometry: ") +
                   ex.err;
        return e;
    }
    const Ptr<Triangulator> tri = Triangulator::create(model, errors.imagePointCov);
    const int N = model->numViews(), M = criterion.quantity == DESIGN_SEGMENT_INTERVAL ? 2 : 1;
    PointSetProblem::validate(*tri, M, errors);  // throws naming the field before the parallel loop

    // 1. Visibility: the pixels of every point (and segment end) in every view (NaN where a view does not see it).
    Mat pixels(K, 2 * N * M, CV_64F, Scalar(std::numeric_limits<double>::quiet_NaN()));
    std::vector<double> pointViolation(K, 0.0);
    std::vector<int> bit(K, DESIGN_FEASIBLE);  // the violation of each point
    std::vector<String> why(K);
    parallel_for_(Range(0, K), [&](const Range& range) {
        for (int j = range.start; j < range.end; ++j)
        {
            const Vec3d X = volumePoint(j);
            int status = STATUS_OK;
            for (int m = 0; m < M && status == STATUS_OK; ++m)
                for (int view = 0; view < N && status == STATUS_OK; ++view)
                {
                    const Vec3d x = M == 2 ? X + (2 * m - 1) * halfSegment : X;
                    Vec2d q;
                    status = model->projectPoint(view, x, q);
                    double v = 1;
                    if (status == STATUS_OK && !model->isInImage(view, Point2d(q[0], q[1])))
                    {
                        status = STATUS_OUTSIDE_IMAGE;
                        const Size size = model->imageSize(view);
                        v = std::min(1.0, distanceOutside(size, q) / std::hypot(size.width, size.height));
                    }
                    if (status == STATUS_OK)
                    {
                        pixels.at<double>(j, 2 * (view * M + m)) = q[0];
                        pixels.at<double>(j, 2 * (view * M + m) + 1) = q[1];
                        continue;
                    }
                    pointViolation[j] = v;
                    bit[j] = status == STATUS_TOTAL_INTERNAL_REFLECTION ? DESIGN_TOTAL_INTERNAL_REFLECTION : DESIGN_NOT_VISIBLE;
                    why[j] = (M == 2 ? format("the segment end (%g, %g, %g) mm of ", x[0], x[1], x[2]) : String()) +
                             pointText(j, X) + " " + notSeenText(status, view, q);
                }
            e.pointStatus.at<int>(j) = status;
        }
    });
    // The constraints, in point order (so that the reason is the first point's whatever the thread count).
    for (int j = 0; j < K; ++j)
        addViolation(e, bit[j], pointViolation[j] / K,
                     (bit[j] == DESIGN_TOTAL_INTERNAL_REFLECTION ? "total internal reflection over the used field: "
                                                                 : "the working volume is not seen by every view: ") + why[j]);
    usedField(*model, pixels, M, e);
    e.envelope = d->envelopeSize(model, volume);
    const double maxEnvelope = d->maxEnvelope();
    if (maxEnvelope > 0 && e.envelope > maxEnvelope)
        addViolation(e, DESIGN_ENVELOPE, e.envelope / maxEnvelope - 1,
                     format("the %s needed, %g mm, exceeds the limit %g mm", d->envelopeName().c_str(), e.envelope,
                            maxEnvelope));
    if (e.violations != DESIGN_FEASIBLE)
        return e;  // the criterion of a design that cannot be used is not computed

    // 2. The quantity at every point.
    parallel_for_(Range(0, K), [&](const Range& range) {
        for (int j = range.start; j < range.end; ++j)
        {
            const Vec3d X = volumePoint(j);
            Mat P(M, 2 * N, CV_64F);
            for (int m = 0; m < M; ++m)
                for (int c = 0; c < 2 * N; ++c)
                    P.at<double>(m, c) = pixels.at<double>(j, 2 * ((c / 2) * M + m) + c % 2);
            int status = STATUS_OK;
            double value = 0;
            if (M == 1)
            {
                const PointUncertainty u = propagator->propagatePoint(tri, P, errors, X);
                status = u.status;
                const Matx33d& C = u.covariance;
                value = criterion.quantity == DESIGN_SIGMA_Z ? std::sqrt(C(2, 2)) : std::sqrt(C(0, 0) + C(1, 1) + C(2, 2));
            }
            else
            {
                const MeasurementUncertainty u = measurementPropagator->estimate(tri, segment, P, errors, segmentEnds(j));
                status = u.status;
                value = 0.5 * (u.interval.upper - u.interval.lower);
            }
            if (status == STATUS_OK && !std::isfinite(value))
                status = STATUS_INVALID_INPUT;
            e.pointStatus.at<int>(j) = status;
            if (status == STATUS_OK)
                e.pointValues.at<double>(j) = value;
        }
    });
    for (int j = 0; j < K; ++j)
        if (e.pointStatus.at<int>(j) != STATUS_OK)
            addViolation(e, DESIGN_ESTIMATE_FAILED, 1.0 / K,
                         "the estimate failed at " + pointText(j, volumePoint(j)) + " (" +
                             statusName(e.pointStatus.at<int>(j)) + ")");
    if (e.violations != DESIGN_FEASIBLE)
        return e;

    // The statistic.
    if (criterion.statistic == DESIGN_MAXIMUM)
    {
        int best = 0;
        for (int j = 1; j < K; ++j)
            if (e.pointValues.at<double>(j) > e.pointValues.at<double>(best))
                best = j;
        e.criticalPoints = {best};
        e.criticalWeights = {1.0};
    }
    else
    {
        std::vector<int> order(K);
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(),
                         [&](int a, int b) { return e.pointValues.at<double>(a) < e.pointValues.at<double>(b); });
        const double h = 0.95 * (K - 1);
        const int lo = (int)std::floor(h);
        const double f = h - lo;
        e.criticalPoints = {order[lo]};
        e.criticalWeights = {1 - f};
        if (f > 0)
        {
            e.criticalPoints.push_back(order[lo + 1]);
            e.criticalWeights.push_back(f);
        }
    }
    e.value = 0;
    for (size_t i = 0; i < e.criticalPoints.size(); ++i)
        e.value += e.criticalWeights[i] * e.pointValues.at<double>(e.criticalPoints[i]);
    return e;
}

}  // namespace detail

DesignEvaluation evaluateDesign(const Ptr<SystemDesign>& design, InputArray volumePoints,
                                const DesignCriterion& criterion, const InputErrors& errors)
{
    const detail::DesignSetup setup(design, volumePoints, criterion, errors);
    return setup.evaluate(design);
}

DesignMonteCarloCheck checkDesignByMonteCarlo(const Ptr<SystemDesign>& design, InputArray volumePoints,
                                              const DesignCriterion& criterion, const InputErrors& errors,
                                              const MonteCarloPropagator::Params& params)
{
    const detail::DesignSetup setup(design, volumePoints, criterion, errors);
    const DesignEvaluation e = setup.evaluate(design);
    DesignMonteCarloCheck c;
    c.predicted = e.value;
    if (e.violations != DESIGN_FEASIBLE)
    {
        c.status = STATUS_INVALID_INPUT;
        return c;
    }
    const Ptr<ImageFormationModel> model = design->createModel();
    const Ptr<Triangulator> tri = Triangulator::create(model, errors.imagePointCov);
    const int N = model->numViews();
    const bool segmentCriterion = criterion.quantity == DESIGN_SEGMENT_INTERVAL;
    double variance = 0;
    c.monteCarlo = 0;
    c.numSamples = params.numSamples;
    for (size_t i = 0; i < e.criticalPoints.size(); ++i)
    {
        const int j = e.criticalPoints[i];
        MonteCarloPropagator::Params mp = params;
        mp.seed = (int)(uint32_t)((int64)params.seed + j);  // independent draws for each point
        mp.keepSamples = criterion.quantity == DESIGN_SIGMA_3D;
        mp.probability = criterion.probability;
        const Ptr<MonteCarloPropagator> mc = MonteCarloPropagator::create(mp);
        const Vec3d X = setup.volumePoint(j);
        const Mat truth = segmentCriterion ? setup.segmentEnds(j) : Mat(Matx13d(X[0], X[1], X[2]));
        Mat P(truth.rows, 2 * N, CV_64F);
        for (int m = 0; m < truth.rows; ++m)
            for (int view = 0; view < N; ++view)
            {
                Vec2d q;
                model->projectPoint(view, Vec3d(truth.ptr<double>(m)), q);  // seen: evaluate() checked it
                P.at<double>(m, 2 * view) = q[0];
                P.at<double>(m, 2 * view + 1) = q[1];
            }
        double value = 0, se = 0;
        int status = STATUS_OK;
        if (!segmentCriterion)
        {
            const PointUncertainty u = mc->propagatePoint(tri, P, errors, X);
            status = u.status;
            c.numFailed += u.monteCarlo.numFailed;
            if (status == STATUS_OK && criterion.quantity == DESIGN_SIGMA_Z)
            {
                value = std::sqrt(u.covariance(2, 2));
                se = u.monteCarlo.stderrSigma.at<double>(2);
            }
            else if (status == STATUS_OK)
            {
                // sigma_3D^2 = E|x - mean|^2, estimated by the mean of d_s = |x_s - mean|^2 (times n/(n-1), as the
                // sample covariance); its standard error is sd(d)/sqrt(n), and by the delta method that of the
                // square root is se(sigma^2) / (2 sigma).
                const Mat& Y = u.monteCarlo.samples;
                const int n = Y.rows;
                Mat mean;
                reduce(Y, mean, 0, REDUCE_AVG);
                double s1 = 0, s2 = 0;
                for (int s = 0; s < n; ++s)
                {
                    double d2 = 0;
                    for (int a = 0; a < 3; ++a)
                        d2 += (Y.at<double>(s, a) - mean.at<double>(a)) * (Y.at<double>(s, a) - mean.at<double>(a));
                    s1 += d2;
                    s2 += d2 * d2;
                }
                const double m1 = s1 / n, var = std::max(0.0, s2 / n - m1 * m1);
                value = std::sqrt(u.covariance(0, 0) + u.covariance(1, 1) + u.covariance(2, 2));
                se = std::sqrt(var / n) / (2 * value);
            }
        }
        else
        {
            MeasurementPropagator::Params mp2;
            mp2.probability = criterion.probability;
            const MeasurementUncertainty u =
                MeasurementPropagator::create(mc, mp2)->estimate(tri, SegmentLength::create(), P, errors, truth);
            status = u.status;
            c.numFailed += u.numFailed;
            value = 0.5 * (u.interval.upper - u.interval.lower);
            se = 0.5 * std::sqrt(u.stderrLower * u.stderrLower + u.stderrUpper * u.stderrUpper);
        }
        if (status != STATUS_OK)
        {
            c.status = status;
            return c;
        }
        c.points.push_back(j);
        c.monteCarlo += e.criticalWeights[i] * value;
        variance += e.criticalWeights[i] * e.criticalWeights[i] * se * se;
    }
    c.stderrMonteCarlo = std::sqrt(variance);
    c.tolerance = 0.02 * c.predicted + 4 * c.stderrMonteCarlo;
    c.agrees = std::abs(c.monteCarlo - c.predicted) <= c.tolerance;
    return c;
}

}  // namespace stereo_uncertainty
}  // namespace cv
