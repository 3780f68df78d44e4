// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Triangulation throughput: our optimal triangulation (eq. 4, LM with analytic Jacobians) against OpenCV's
// cv::undistortPoints + cv::triangulatePoints (linear DLT) on the same noisy pixels of the paper rig, and the
// ray-distance cost (eq. 6). Items per second = points per second, on one thread (the per-point cost; batch
// calls spread points over all cores).
#include <benchmark/benchmark.h>

#include "opencv2/calib3d.hpp"
#include "opencv2/stereo_uncertainty.hpp"

using namespace cv;
using namespace cv::stereo_uncertainty;

namespace {

//! Noisy stacked pixels (u1, v1, u2, v2) of points spread over the paper rig's working volume; fixed seed.
Mat noisyRigPixels(const ImageFormationModel& rig, int count)
{
    RNG rng(42);
    Mat P(count, 4, CV_64F);
    for (int i = 0; i < count; ++i)
    {
        const double z = rng.uniform(1000.0, 3000.0);
        const Vec3d X(100 + rng.uniform(-0.15, 0.15) * z, rng.uniform(-0.15, 0.15) * z, z);
        for (int v = 0; v < 2; ++v)
        {
            Vec2d p;
            CV_Assert(rig.projectPoint(v, X, p) == STATUS_OK);
            P.at<double>(i, 2 * v) = p[0] + rng.gaussian(1.0);
            P.at<double>(i, 2 * v + 1) = p[1] + rng.gaussian(1.0);
        }
    }
    return P;
}

void BM_Triangulator_pinholeReprojection(benchmark::State& state)
{
    setNumThreads(1);
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Mat P = noisyRigPixels(*rig, 1000);
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    int i = 0;
    for (auto _ : state)
    {
        Vec3d x;
        benchmark::DoNotOptimize(tri->triangulatePoint(P.ptr<double>(i), x));
        benchmark::DoNotOptimize(x);
        i = (i + 1) % P.rows;
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Triangulator_pinholeReprojection);

void BM_Triangulator_pinholeRayDistance(benchmark::State& state)
{
    setNumThreads(1);
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Mat P = noisyRigPixels(*rig, 1000);
    Triangulator::Params params;
    params.cost = COST_RAY_DISTANCE;
    const Ptr<Triangulator> tri = Triangulator::create(rig, noArray(), params);
    int i = 0;
    for (auto _ : state)
    {
        Vec3d x;
        benchmark::DoNotOptimize(tri->triangulatePoint(P.ptr<double>(i), x));
        i = (i + 1) % P.rows;
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Triangulator_pinholeRayDistance);

//! Batch of N points through our batch API and through OpenCV's undistort + DLT, same pixels.
void BM_Triangulator_batch(benchmark::State& state)
{
    setNumThreads(1);
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Mat P = noisyRigPixels(*rig, (int)state.range(0));
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    Mat X, S;
    for (auto _ : state)
    {
        tri->triangulate(P, X, S);
        benchmark::DoNotOptimize(X.data);
    }
    state.SetItemsProcessed(state.iterations() * P.rows);
}
BENCHMARK(BM_Triangulator_batch)->Arg(1000);

void BM_OpenCV_undistortPointsTriangulatePoints(benchmark::State& state)
{
    setNumThreads(1);
    const Ptr<ImageFormationModel> model = builtinModel("paper-rig");
    const Ptr<PinholeRigModel> rig = model.dynamicCast<PinholeRigModel>();
    const Mat P = noisyRigPixels(*rig, (int)state.range(0));
    Mat p1 = P.colRange(0, 2).clone().reshape(2), p2 = P.colRange(2, 4).clone().reshape(2);
    Mat R, t;
    rig->getPose(1, R, t);
    Mat P1 = Mat::eye(3, 4, CV_64F), P2(3, 4, CV_64F);
    R.copyTo(P2.colRange(0, 3));
    t.copyTo(P2.col(3));
    const Mat K1 = rig->cameraMatrix(0), D1 = rig->distCoeffs(0), K2 = rig->cameraMatrix(1), D2 = rig->distCoeffs(1);
    Mat n1, n2, X4;
    for (auto _ : state)
    {
        undistortPoints(p1, n1, K1, D1);
        undistortPoints(p2, n2, K2, D2);
        cv::triangulatePoints(P1, P2, n1, n2, X4);
        benchmark::DoNotOptimize(X4.data);
    }
    state.SetItemsProcessed(state.iterations() * P.rows);
}
BENCHMARK(BM_OpenCV_undistortPointsTriangulatePoints)->Arg(1000);

}  // namespace

BENCHMARK_MAIN();
