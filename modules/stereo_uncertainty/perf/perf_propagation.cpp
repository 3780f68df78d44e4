// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Time per point of the three error estimation methods against OpenCV's cv::undistortPoints x 2 +
// cv::triangulatePoints (DLT) in the same run (perf_dlt_reference.hpp: counter xDLT = our time per point /
// the DLT's per point). Linearization and the UT run point by point on one thread (propagatePoint, which
// triangulates the point too) through the DLT reference's 2*10^4 noisy points of the paper rig, without and
// with calibration error (a dense diagonal Sigma_k on all 24 parameters: 1e-3 relative, 1e-3 absolute on the
// zero ones); Monte Carlo runs 10^5 samples of one point (0, 0, 2000) mm, on 1 and 2 threads (wall time), and
// propagateBatch() the linearization and the UT over 4000 points on 1 and 2 threads (wall time).
// The second argument is the triangulation solver (0 fixed-size, 1 cv::LMSolver).
#include "perf_dlt_reference.hpp"

using namespace su_perf;

namespace {

//! Sigma_k for the benchmarks: 1e-3 relative on every non-zero parameter, 1e-3 absolute on the zero ones.
Mat denseParamCov(const ImageFormationModel& model)
{
    Mat k;
    model.getParams(k);
    Mat sd(k.rows, 1, CV_64F);
    for (int i = 0; i < k.rows; ++i)
        sd.at<double>(i) = 1e-3 * std::max(1.0, std::abs(k.at<double>(i)));
    return Mat::diag(sd.mul(sd));
}

InputErrors rigErrors(bool calibrationError)
{
    InputErrors errors;
    errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(1.0));
    if (calibrationError)
        errors.paramCov = denseParamCov(*rigReference().rig);
    return errors;
}

Ptr<Triangulator> rigTriangulator(int solver)
{
    Triangulator::Params params;
    params.solver = solver;
    return Triangulator::create(rigReference().rig, Mat(1, 1, CV_64F, Scalar(1.0)), params);
}

//! range(0): calibration error (0/1), range(1): solver. One point per iteration, cycling; one thread.
void runPointByPoint(benchmark::State& state, const Ptr<ErrorPropagator>& prop)
{
    const RigReference& ref = rigReference();
    const InputErrors errors = rigErrors(state.range(0) != 0);
    const Ptr<Triangulator> tri = rigTriangulator((int)state.range(1));
    setNumThreads(1);
    DltReference dlt;
    int i = 0, failed = 0;
    for (auto _ : state)
    {
        const PointUncertainty u = prop->propagatePoint(tri, ref.P.row(i), errors);
        failed += u.status != STATUS_OK;
        benchmark::DoNotOptimize(u.covariance.val[0]);
        i = i + 1 < ref.P.rows ? i + 1 : 0;
    }
    dlt.report(state, state.iterations());
    state.counters["failed"] = failed;
    setNumThreads(-1);
}

void BM_LinearizationPropagator_point(benchmark::State& state) { runPointByPoint(state, LinearizationPropagator::create()); }
BENCHMARK(BM_LinearizationPropagator_point)->ArgNames({"calib", "solver"})->ArgsProduct({{0, 1}, {0, 1}});

void BM_UnscentedPropagator_point(benchmark::State& state) { runPointByPoint(state, UnscentedPropagator::create()); }
BENCHMARK(BM_UnscentedPropagator_point)->ArgNames({"calib", "solver"})->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

//! 10^5 samples of the point (0, 0, 2000) mm at sigma_p = 1 px; range(0): threads, range(1): solver. Wall time.
void BM_MonteCarloPropagator_point100k(benchmark::State& state)
{
    const Ptr<PinholeRigModel>& rig = rigReference().rig;
    Mat p(1, 4, CV_64F);
    for (int v = 0; v < 2; ++v)
    {
        Vec2d q;
        CV_Assert(rig->projectPoint(v, Vec3d(0, 0, 2000), q) == STATUS_OK);
        p.at<double>(2 * v) = q[0];
        p.at<double>(2 * v + 1) = q[1];
    }
    const InputErrors errors = rigErrors(false);
    const Ptr<Triangulator> tri = rigTriangulator((int)state.range(1));
    MonteCarloPropagator::Params mp;
    mp.numSamples = 100000;
    const Ptr<MonteCarloPropagator> mc = MonteCarloPropagator::create(mp);
    DltReference dlt(true);
    setNumThreads((int)state.range(0));
    int failed = 0;
    for (auto _ : state)
    {
        const PointUncertainty u = mc->propagatePoint(tri, p, errors);
        failed = u.monteCarlo.numFailed;
        benchmark::DoNotOptimize(u.covariance.val[0]);
    }
    setNumThreads(-1);
    dlt.report(state, state.iterations());
    state.counters["failed"] = failed;
}
BENCHMARK(BM_MonteCarloPropagator_point100k)->ArgNames({"threads", "solver"})->ArgsProduct({{1, 2}, {0, 1}})
    ->UseRealTime()->Unit(benchmark::kMillisecond);

/** propagateBatch() over the first 4000 reference points (cv::parallel_for_ over the rows); range(0): threads,
range(1): method (0 linearization, 1 UT), no calibration error, fixed-size solver. Wall time against the DLT's
wall time, so that threads:2 / threads:1 is the scaling on this machine (noisy when it is shared). */
void BM_propagateBatch(benchmark::State& state)
{
    const Mat P = rigReference().P.rowRange(0, 4000);
    const InputErrors errors = rigErrors(false);
    const Ptr<Triangulator> tri = rigTriangulator(SOLVER_FIXED_SIZE);
    const Ptr<ErrorPropagator> prop = state.range(1) == 0 ? Ptr<ErrorPropagator>(LinearizationPropagator::create())
                                                          : Ptr<ErrorPropagator>(UnscentedPropagator::create());
    DltReference dlt(true);
    setNumThreads((int)state.range(0));
    Mat means, covs, status;
    for (auto _ : state)
    {
        prop->propagateBatch(tri, P, errors, means, covs, noArray(), status);
        benchmark::DoNotOptimize(covs.data);
    }
    setNumThreads(-1);
    dlt.report(state, state.iterations() * P.rows);
    state.counters["failed"] = P.rows - countNonZero(status == STATUS_OK);
}
BENCHMARK(BM_propagateBatch)->ArgNames({"threads", "method"})->ArgsProduct({{1, 2}, {0, 1}})->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
