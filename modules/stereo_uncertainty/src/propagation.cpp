// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// What the error estimation methods of section 2 of Gorevoy et al. 2018 share: the result types, the
// entry points of ErrorPropagator built on propagatePoints(), the factory by method and the two-camera free
// function. The methods themselves: linearization_propagator.cpp (eq. 8-10), unscented_propagator.cpp
// (eq. 12-14), monte_carlo_propagator.cpp.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "point_set_problem.hpp"


namespace cv {
namespace stereo_uncertainty {

// ---- result types -------------------------------------------------------------------------------------

Vec3d PointUncertainty::sigma() const
{
    return Vec3d(std::sqrt(std::max(0.0, covariance(0, 0))), std::sqrt(std::max(0.0, covariance(1, 1))),
                 std::sqrt(std::max(0.0, covariance(2, 2))));
}

ConfidenceEllipsoid PointUncertainty::ellipsoid(double probability) const
{
    const double q = chiSquaredQuantile(probability, 3);
    Mat values, vectors;
    eigen(Mat(covariance), values, vectors);  // descending eigenvalues, eigenvectors as rows
    ConfidenceEllipsoid e;
    e.center = mean;
    e.probability = probability;
    for (int i = 0; i < 3; ++i)
    {
        e.semiAxes[i] = std::sqrt(std::max(0.0, values.at<double>(i)) * q);
        for (int a = 0; a < 3; ++a)
            e.axes(a, i) = vectors.at<double>(i, a);
    }
    return e;
}

PointUncertainty PointSetUncertainty::point(int j) const
{
    PointUncertainty u;
    u.status = status;
    u.method = method;
    if (status != STATUS_OK)
        return u;
    CV_CheckGE(j, 0, "j must be a point index");
    CV_CheckLT(j, mean.rows, "j must be a point index");
    for (int a = 0; a < 3; ++a)
    {
        u.mean[a] = mean.at<double>(j, a);
        u.bias[a] = bias.at<double>(j, a);
        for (int b = 0; b < 3; ++b)
            u.covariance(a, b) = covariance.at<double>(3 * j + a, 3 * j + b);
    }
    return u;
}

// ---- shared entry points ------------------------------------------------------------------------------

PointFunction::~PointFunction() {}

PointSetUncertainty ErrorPropagator::propagatePoints(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                                     const InputErrors& errors, InputArray truePoints) const
{
    if (!triangulator)
        CV_Error(Error::StsNullPtr, "triangulator must not be null");
    const Mat P = detail::toPointMatrix(imagePoints, 2 * triangulator->getModel()->numViews(), "imagePoints");
    const int M = P.rows;
    Mat reference;
    if (!truePoints.empty() && M > 0)
    {
        reference = detail::toPointMatrix(truePoints, 3, "truePoints");
        if (reference.rows != M)
            CV_Error(Error::StsBadSize, format("truePoints must have one row per image point row (%d), got %d", M,
                                               reference.rows));
        detail::checkFinite(reference, "truePoints");
    }
    const FunctionUncertainty e = propagateFunction(triangulator, P, errors, detail::IdentityFunction(3 * M));
    PointSetUncertainty u;
    u.method = method();
    u.status = e.status;
    u.monteCarlo = e.monteCarlo;
    if (e.status != STATUS_OK)
        return u;
    u.mean = e.mean.reshape(1, M).clone();
    u.bias = u.mean - (reference.empty() ? e.nominalPoints : reference);
    u.covariance = e.covariance;
    return u;
}

PointUncertainty ErrorPropagator::propagatePoint(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                                 const InputErrors& errors, InputArray truePoint) const
{
    if (!triangulator)
        CV_Error(Error::StsNullPtr, "triangulator must not be null");
    PointUncertainty u;  // the one result object (returned in place: its eight Mats are not moved)
    const detail::SinglePointPropagation* direct = detail::singlePointPropagation(*this);
    if (!direct)
        direct = detail::unscentedSinglePointPropagation(*this);
    if (direct && direct->propagateSinglePoint(triangulator, imagePoints, errors, truePoint, u))
        return u;
    const Mat p = detail::toColumnVector(imagePoints, "imagePoints");
    Mat tp;
    if (!truePoint.empty())
        tp = detail::toColumnVector(truePoint, "truePoint").reshape(1, 1);
    const PointSetUncertainty set = propagatePoints(triangulator, p.reshape(1, 1), errors, tp);
    u = set.point(0);
    u.monteCarlo = set.monteCarlo;
    return u;
}

void ErrorPropagator::propagateBatch(const Ptr<Triangulator>& triangulator, InputArray imagePoints,
                                     const InputErrors& errors, OutputArray means, OutputArray covariances,
                                     OutputArray biases, OutputArray status) const
{
    if (!triangulator)
        CV_Error(Error::StsNullPtr, "triangulator must not be null");
    const int n2 = 2 * triangulator->getModel()->numViews();
    const Mat P = detail::toPointMatrix(imagePoints, n2, "imagePoints");
    const int K = P.rows;
    // Validate the errors once, on the first point's shape, so a bad argument throws instead of failing every row.
    if (K > 0)
        detail::PointSetProblem::validate(*triangulator, 1, errors);
    means.create(K, 3, CV_64F);
    covariances.create(K, 9, CV_64F);
    Mat Mn = means.getMat(), C = covariances.getMat(), B, S;
    if (biases.needed()) { biases.create(K, 3, CV_64F); B = biases.getMat(); }
    if (status.needed()) { status.create(K, 1, CV_32S); S = status.getMat(); }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // Monte Carlo: each row its own random stream, seeded from (seed, row), so that identical rows get
    // independent samples; it does not depend on which thread runs the row.
    const MonteCarloPropagator* monteCarlo = dynamic_cast<const MonteCarloPropagator*>(this);
    parallel_for_(Range(0, K), [&](const Range& r) {
        for (int i = r.start; i < r.end; ++i)
        {
            // A row with a non-finite entry gets its status (propagatePoints() would throw for the whole batch).
            // propagatePoint(): the propagators' direct paths where they apply, else propagatePoints() of the row.
            // The row as a header on P's data without P's reference count: P.row(i) increments and decrements that
            // one atomic counter for every row, and on two threads its cache line went back and forth per row (a
            // linearization row is ~1 us).
            const double* row = P.ptr<double>(i);
            const Mat rowHeader(1, n2, CV_64F, const_cast<double*>(row));
            PointUncertainty u;
            u.status = std::all_of(row, row + n2, [](double v) { return std::isfinite(v); }) ? STATUS_OK
                                                                                          : STATUS_INVALID_INPUT;
            if (u.status == STATUS_OK)
            {
                Ptr<ErrorPropagator> rowPropagator;
                if (monteCarlo)
                {
                    MonteCarloPropagator::Params params = monteCarlo->getParams();
                    params.seed = detail::monteCarloRowSeed(params.seed, i);
                    rowPropagator = MonteCarloPropagator::create(params);
                }
                const ErrorPropagator& propagator = rowPropagator ? *rowPropagator : *this;
                u = propagator.propagatePoint(triangulator, rowHeader, errors);
            }
            const bool ok = u.status == STATUS_OK;
            for (int a = 0; a < 3; ++a)
            {
                Mn.at<double>(i, a) = ok ? u.mean[a] : nan;
                if (!B.empty()) B.at<double>(i, a) = ok ? u.bias[a] : nan;
                for (int b = 0; b < 3; ++b)
                    C.at<double>(i, 3 * a + b) = ok ? u.covariance(a, b) : nan;
            }
            if (!S.empty()) S.at<int>(i) = u.status;
        }
    });
}

Ptr<ErrorPropagator> createErrorPropagator(int method)
{
    switch (method)
    {
    case METHOD_LINEARIZATION: return LinearizationPropagator::create();
    case METHOD_UNSCENTED: return UnscentedPropagator::create();
    case METHOD_MONTE_CARLO: return MonteCarloPropagator::create();
    case METHOD_POINT_SAMPLING: return PointSamplingPropagator::create();
    default:
        CV_Error(Error::StsOutOfRange, format("method must be METHOD_LINEARIZATION, METHOD_UNSCENTED, METHOD_MONTE_CARLO "
                                              "or METHOD_POINT_SAMPLING, got %d", method));
    }
}

void estimateStereoPointUncertainty(InputArray cameraMatrix1, InputArray distCoeffs1, InputArray cameraMatrix2,
                                    InputArray distCoeffs2, InputArray R, InputArray T, InputArray imagePoints1,
                                    InputArray imagePoints2, InputArray imagePointCov, InputArray calibrationCov,
                                    OutputArray points3d, OutputArray pointCovs, OutputArray status, int method)
{
    const Ptr<PinholeRigModel> rig = PinholeRigModel::create(cameraMatrix1, distCoeffs1, cameraMatrix2, distCoeffs2,
                                                             Size(), R, T);
    const Mat stacked = detail::stackStereoImagePoints(imagePoints1, imagePoints2);
    InputErrors errors;
    errors.imagePointCov = imagePointCov.getMat();
    errors.paramCov = calibrationCov.getMat();
    Triangulator::Params tp;
    tp.cost = COST_REPROJECTION;
    const Ptr<Triangulator> tri = Triangulator::create(rig, imagePointCov, tp);
    createErrorPropagator(method)->propagateBatch(tri, stacked, errors, points3d, pointCovs, noArray(), status);
}

}  // namespace stereo_uncertainty
}  // namespace cv
