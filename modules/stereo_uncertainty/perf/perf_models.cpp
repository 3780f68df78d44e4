// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Benchmarks of PinholeRigModel's per-point core, the calls that Monte Carlo propagation and triangulation
// make millions of times: projectPoint() with and without Jacobians, and backprojectPoint() (Newton's method
// on the distortion). Arguments: number of points per iteration, number of distortion coefficients (5: the
// paper's rig, k1 = 0.1; 14: every term of OpenCV's model, tilt included).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "opencv2/stereo_uncertainty.hpp"

namespace {

using namespace cv;
using namespace cv::stereo_uncertainty;

//! The two-camera rig of section 3 of Gorevoy et al. 2018 (f = 25 mm on 6 um pixels, baseline 200 mm, 0.1 rad),
//! with the paper's k1 = 0.1 (5 coefficients) or a realistic full 14-coefficient distortion.
Ptr<PinholeRigModel> benchmarkRig(int numDist)
{
    const double f = 25.0 / 0.006;
    const Matx33d A(f, 0, 800, 0, f, 600, 0, 0, 1);
    Mat D = (Mat_<double>(1, 5) << 0.1, 0, 0, 0, 0);
    if (numDist == 14)
        D = (Mat_<double>(1, 14) << 0.1, -0.05, 1e-3, -5e-4, 0.01, 0.02, -0.01, 3e-3, 1e-3, -2e-4, 5e-4, 1e-4, 0.01,
             -0.005);
    const Matx33d R(std::cos(0.1), 0, std::sin(0.1), 0, 1, 0, -std::sin(0.1), 0, std::cos(0.1));
    const Vec3d T = -(R * Vec3d(200, 0, 0));
    return PinholeRigModel::create(A, D, A, D, Size(1600, 1200), R, T);
}

//! Points in the working volume of the rig (1000..3000 mm), seen by view 1; fixed seed.
std::vector<Vec3d> worldPoints(int n)
{
    RNG rng(20181201);
    std::vector<Vec3d> X(n);
    for (Vec3d& x : X)
    {
        const double z = rng.uniform(1000., 3000.);
        x = Vec3d(100 + z * rng.uniform(-0.15, 0.15), z * rng.uniform(-0.1, 0.1), z);
    }
    return X;
}

//! Their pixels in view 1.
std::vector<Vec2d> imagePoints(const Ptr<PinholeRigModel>& rig, const std::vector<Vec3d>& X)
{
    std::vector<Vec2d> p(X.size());
    for (size_t i = 0; i < X.size(); ++i)
        CV_Assert(rig->projectPoint(1, X[i], p[i]) == STATUS_OK);
    return p;
}

void BM_PinholeRigModel_project(benchmark::State& state)
{
    const Ptr<PinholeRigModel> rig = benchmarkRig((int)state.range(1));
    const std::vector<Vec3d> X = worldPoints((int)state.range(0));
    for (auto _ : state)
        for (const Vec3d& x : X)
        {
            Vec2d p;
            int status = rig->projectPoint(1, x, p);
            benchmark::DoNotOptimize(status);
            benchmark::DoNotOptimize(p);
        }
    state.SetItemsProcessed(state.iterations() * (int64_t)X.size());
}
BENCHMARK(BM_PinholeRigModel_project)->Args({1000, 5})->Args({1000, 14})->Args({100000, 5});

//! d(u,v)/dX always; d(u,v)/dk too when the third argument is 1 (2 x numParams() entries per point).
void BM_PinholeRigModel_projectWithJacobians(benchmark::State& state)
{
    const Ptr<PinholeRigModel> rig = benchmarkRig((int)state.range(1));
    const std::vector<Vec3d> X = worldPoints((int)state.range(0));
    const bool withParams = state.range(2) != 0;
    std::vector<double> dParams(2 * rig->numParams());
    for (auto _ : state)
        for (const Vec3d& x : X)
        {
            Vec2d p;
            Matx23d dPoint;
            int status = rig->projectPoint(1, x, p, &dPoint, withParams ? dParams.data() : 0);
            benchmark::DoNotOptimize(status);
            benchmark::DoNotOptimize(p);
            benchmark::DoNotOptimize(dPoint);
            benchmark::DoNotOptimize(dParams.data());
            benchmark::ClobberMemory();
        }
    state.SetItemsProcessed(state.iterations() * (int64_t)X.size());
}
BENCHMARK(BM_PinholeRigModel_projectWithJacobians)
    ->Args({1000, 5, 0})
    ->Args({1000, 5, 1})
    ->Args({1000, 14, 0})
    ->Args({1000, 14, 1});

void BM_PinholeRigModel_backproject(benchmark::State& state)
{
    const Ptr<PinholeRigModel> rig = benchmarkRig((int)state.range(1));
    const std::vector<Vec2d> p = imagePoints(rig, worldPoints((int)state.range(0)));
    for (auto _ : state)
        for (const Vec2d& uv : p)
        {
            Ray ray;
            int status = rig->backprojectPoint(1, uv, ray);
            benchmark::DoNotOptimize(status);
            benchmark::DoNotOptimize(ray);
        }
    state.SetItemsProcessed(state.iterations() * (int64_t)p.size());
}
BENCHMARK(BM_PinholeRigModel_backproject)->Args({1000, 5})->Args({1000, 14})->Args({100000, 5});

//! d(c,v)/d(u,v) always; d(c,v)/dk too when the third argument is 1 (6 x numParams() entries per point).
void BM_PinholeRigModel_backprojectWithJacobians(benchmark::State& state)
{
    const Ptr<PinholeRigModel> rig = benchmarkRig((int)state.range(1));
    const std::vector<Vec2d> p = imagePoints(rig, worldPoints((int)state.range(0)));
    const bool withParams = state.range(2) != 0;
    std::vector<double> dParams(6 * rig->numParams());
    for (auto _ : state)
        for (const Vec2d& uv : p)
        {
            Ray ray;
            Matx<double, 6, 2> dImage;
            int status = rig->backprojectPoint(1, uv, ray, &dImage, withParams ? dParams.data() : 0);
            benchmark::DoNotOptimize(status);
            benchmark::DoNotOptimize(ray);
            benchmark::DoNotOptimize(dImage);
            benchmark::DoNotOptimize(dParams.data());
            benchmark::ClobberMemory();
        }
    state.SetItemsProcessed(state.iterations() * (int64_t)p.size());
}
BENCHMARK(BM_PinholeRigModel_backprojectWithJacobians)->Args({1000, 5, 0})->Args({1000, 5, 1})->Args({1000, 14, 1});

}  // namespace

BENCHMARK_MAIN();
