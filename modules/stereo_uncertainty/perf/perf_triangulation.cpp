// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Triangulation throughput against OpenCV's cv::undistortPoints x 2 + cv::triangulatePoints (DLT) on the
// same 2*10^4 noisy pixels of the paper rig in the same run (perf_dlt_reference.hpp: counter xDLT = our time
// per point / the DLT's). Per point on one thread: the ML triangulation (eq. 4) and the ray-distance cost
// (eq. 6) on the rig, and eq. (6) on the paper endoscope (its own 2*10^4 noisy points, sigma_p = 0.3 px), each
// with the fixed-size solver (/0) and cv::LMSolver (/1). The batch call triangulate() on 1 and 2 threads (wall
// time) shows the scaling of its cv::parallel_for_.
#include "perf_dlt_reference.hpp"

using namespace su_perf;

namespace {

Ptr<Triangulator> triangulator(const Ptr<ImageFormationModel>& model, int cost, int solver, double sigma)
{
    Triangulator::Params params;
    params.cost = cost;
    params.solver = solver;
    return Triangulator::create(model, Mat(1, 1, CV_64F, Scalar(sigma * sigma)), params);
}

/** One point per iteration, cycling through P. The counter `failed` is the number of points of P that failed,
each counted once (of the points visited: all of P once the iterations reach P.rows). A count over the
iterations scaled with the passes through P, i.e. with the solver's speed: the one endoscope point that fails
with either solver (STATUS_WRONG_CHANNEL: its noise moves it across the sensor halves) showed as failed=55 for
the fixed-size solver and failed=3 for cv::LMSolver. */
void runPointByPoint(benchmark::State& state, const Triangulator& tri, const Mat& P)
{
    setNumThreads(1);
    DltReference dlt;
    std::vector<unsigned char> failedAt(P.rows, 0);
    int i = 0;
    for (auto _ : state)
    {
        Vec3d x;
        failedAt[i] |= tri.triangulatePoint(P.ptr<double>(i), x) != STATUS_OK;
        benchmark::DoNotOptimize(x);
        i = i + 1 < P.rows ? i + 1 : 0;
    }
    dlt.report(state, state.iterations());
    state.counters["failed"] = (double)std::count(failedAt.begin(), failedAt.end(), 1);
    state.SetLabel(tri.getParams().solver == SOLVER_FIXED_SIZE ? "fixed-size" : "cv::LMSolver");
    setNumThreads(-1);
}

void BM_Triangulator_reprojection(benchmark::State& state)
{
    const RigReference& ref = rigReference();
    runPointByPoint(state, *triangulator(ref.rig, COST_REPROJECTION, (int)state.range(0), 1.0), ref.P);
}
BENCHMARK(BM_Triangulator_reprojection)->Arg(SOLVER_FIXED_SIZE)->Arg(SOLVER_LMSOLVER);

void BM_Triangulator_rayDistance(benchmark::State& state)
{
    const RigReference& ref = rigReference();
    runPointByPoint(state, *triangulator(ref.rig, COST_RAY_DISTANCE, (int)state.range(0), 1.0), ref.P);
}
BENCHMARK(BM_Triangulator_rayDistance)->Arg(SOLVER_FIXED_SIZE)->Arg(SOLVER_LMSOLVER);

void BM_Triangulator_prismRayDistance(benchmark::State& state)
{
    static const Ptr<ImageFormationModel> endoscope = builtinModel("paper-endoscope");
    static const Mat P = noisyImagePoints(*endoscope, Vec3d(-5, -5, 10), Vec3d(5, 5, 40), 0.3, kReferencePoints, 2019);
    runPointByPoint(state, *triangulator(endoscope, COST_RAY_DISTANCE, (int)state.range(0), 0.3), P);
}
BENCHMARK(BM_Triangulator_prismRayDistance)->Arg(SOLVER_FIXED_SIZE)->Arg(SOLVER_LMSOLVER);

//! triangulate() on all reference points per iteration, on range(0) threads; wall time.
void BM_Triangulator_batch(benchmark::State& state)
{
    const RigReference& ref = rigReference();
    const Ptr<Triangulator> tri = triangulator(ref.rig, COST_REPROJECTION, SOLVER_FIXED_SIZE, 1.0);
    DltReference dlt(true);
    setNumThreads((int)state.range(0));
    Mat X, S;
    for (auto _ : state)
    {
        tri->triangulate(ref.P, X, S);
        benchmark::DoNotOptimize(X.data);
    }
    setNumThreads(-1);
    dlt.report(state, state.iterations() * ref.P.rows);
}
BENCHMARK(BM_Triangulator_batch)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

//! The reference itself, as a benchmark: xDLT close to 1 says the bracketing measures what the loop does.
void BM_OpenCV_undistortPointsTriangulatePoints(benchmark::State& state)
{
    DltReference dlt;
    std::vector<double> perPoint;
    for (auto _ : state)
        timeDlt(1, false, perPoint);
    dlt.report(state, state.iterations() * kReferencePoints);
}
BENCHMARK(BM_OpenCV_undistortPointsTriangulatePoints)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
