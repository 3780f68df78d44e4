// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// PrismModel throughput on the canonical endoscope: the closed-form back-projection and the ray-aiming
// forward map, each plain and with its Jacobians (d/d pixel or d/d point, and d/dk). Items per second =
// points per second on one thread (the per-point core; the batch calls spread points over all cores).
// Monte Carlo with 1e5-1e6 samples projects each sample into both views, so a few microseconds per
// projection keeps a run within seconds.
#include <benchmark/benchmark.h>

#include <vector>

#include "opencv2/stereo_uncertainty.hpp"

using namespace cv;
using namespace cv::stereo_uncertainty;

namespace {

const int kNumPoints = 4096;

//! Pixels of both halves (view, u, v) with a ray, uniformly over the sensor; fixed seed.
std::vector<std::pair<int, Vec2d> > validPixels(const PrismModel& m)
{
    RNG rng(42);
    std::vector<std::pair<int, Vec2d> > px;
    while ((int)px.size() < kNumPoints)
    {
        const Vec2d p(rng.uniform(0.0, 1919.0), rng.uniform(0.0, 1079.0));
        const int view = p[0] < 960 ? 0 : 1;
        Ray r;
        if (m.backprojectPoint(view, p, r) == STATUS_OK)
            px.push_back(std::make_pair(view, p));
    }
    return px;
}

//! World points filling the working volume (z 10..40 mm) inside both views' common field; fixed seed.
std::vector<Vec3d> workingVolume()
{
    RNG rng(7);
    std::vector<Vec3d> X(kNumPoints);
    for (Vec3d& x : X)
    {
        const double z = rng.uniform(10.0, 40.0);
        x = Vec3d(rng.uniform(-0.4, 0.4) * z, rng.uniform(-0.4, 0.4) * z, z);
    }
    return X;
}

void BM_PrismModel_backproject(benchmark::State& state)
{
    const Ptr<PrismModel> m = PrismModel::create();
    const std::vector<std::pair<int, Vec2d> > px = validPixels(*m);
    size_t i = 0;
    for (auto _ : state)
    {
        Ray r;
        benchmark::DoNotOptimize(m->backprojectPoint(px[i].first, px[i].second, r));
        benchmark::DoNotOptimize(r);
        i = (i + 1) % px.size();
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PrismModel_backproject);

void BM_PrismModel_backprojectJacobians(benchmark::State& state)
{
    const Ptr<PrismModel> m = PrismModel::create();
    const std::vector<std::pair<int, Vec2d> > px = validPixels(*m);
    const bool withParams = state.range(0) != 0;
    std::vector<double> dParams(6 * m->numParams());
    size_t i = 0;
    for (auto _ : state)
    {
        Ray r;
        Matx<double, 6, 2> dImage;
        benchmark::DoNotOptimize(
            m->backprojectPoint(px[i].first, px[i].second, r, &dImage, withParams ? dParams.data() : 0));
        benchmark::DoNotOptimize(dImage);
        benchmark::DoNotOptimize(dParams.data());
        i = (i + 1) % px.size();
    }
    state.SetItemsProcessed(state.iterations());
    state.SetLabel(withParams ? "d/dpixel and d/dk" : "d/dpixel");
}
BENCHMARK(BM_PrismModel_backprojectJacobians)->Arg(0)->Arg(1);

void BM_PrismModel_project(benchmark::State& state)
{
    const Ptr<PrismModel> m = PrismModel::create();
    const std::vector<Vec3d> X = workingVolume();
    size_t i = 0;
    int failed = 0;
    for (auto _ : state)
    {
        Vec2d p;
        const int st = m->projectPoint((int)(i & 1), X[i], p);
        failed += st != STATUS_OK;
        benchmark::DoNotOptimize(p);
        i = (i + 1) % X.size();
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["failed"] = failed;
}
BENCHMARK(BM_PrismModel_project);

void BM_PrismModel_projectJacobians(benchmark::State& state)
{
    const Ptr<PrismModel> m = PrismModel::create();
    const std::vector<Vec3d> X = workingVolume();
    const bool withParams = state.range(0) != 0;
    std::vector<double> dParams(2 * m->numParams());
    size_t i = 0;
    for (auto _ : state)
    {
        Vec2d p;
        Matx23d dPoint;
        benchmark::DoNotOptimize(m->projectPoint((int)(i & 1), X[i], p, &dPoint, withParams ? dParams.data() : 0));
        benchmark::DoNotOptimize(dPoint);
        benchmark::DoNotOptimize(dParams.data());
        i = (i + 1) % X.size();
    }
    state.SetItemsProcessed(state.iterations());
    state.SetLabel(withParams ? "d/dX and d/dk" : "d/dX");
}
BENCHMARK(BM_PrismModel_projectJacobians)->Arg(0)->Arg(1);

//! The batch call over many points (parallel_for_ over all cores), items = points.
void BM_PrismModel_projectBatch(benchmark::State& state)
{
    const Ptr<PrismModel> m = PrismModel::create();
    const std::vector<Vec3d> X = workingVolume();
    Mat p, st;
    for (auto _ : state)
    {
        m->project(0, X, p, st);
        benchmark::DoNotOptimize(p.data);
    }
    state.SetItemsProcessed(state.iterations() * (int64_t)X.size());
}
BENCHMARK(BM_PrismModel_projectBatch);

}  // namespace

BENCHMARK_MAIN();
