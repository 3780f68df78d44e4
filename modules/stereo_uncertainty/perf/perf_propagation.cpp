// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Time per point of the three error estimation methods, for both built-in models, without and with
// calibration error. Monte Carlo runs 10^5 samples per point on all cores (the others on one thread, which is
// how propagateBatch uses them); items per second = points per second.
#include <benchmark/benchmark.h>

#include "opencv2/stereo_uncertainty.hpp"

using namespace cv;
using namespace cv::stereo_uncertainty;

namespace {

struct Setup
{
    Ptr<ImageFormationModel> model;
    Ptr<Triangulator> tri;
    Mat p;
    InputErrors errors;
};

//! model 0: paper-rig, point (0, 0, 2000), sigma_p = 1; model 1: paper-endoscope, (0, 0, 25), sigma_p = 0.3.
Setup makeSetup(int which, bool calibrationError)
{
    Setup s;
    s.model = builtinModel(which == 0 ? "paper-rig" : "paper-endoscope");
    const Vec3d X = which == 0 ? Vec3d(0, 0, 2000) : Vec3d(0, 0, 25);
    const double sigma = which == 0 ? 1.0 : 0.3;
    s.p.create(1, 4, CV_64F);
    for (int v = 0; v < 2; ++v)
    {
        Vec2d q;
        CV_Assert(s.model->projectPoint(v, X, q) == STATUS_OK);
        s.p.at<double>(2 * v) = q[0];
        s.p.at<double>(2 * v + 1) = q[1];
    }
    s.errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(sigma * sigma));
    if (calibrationError)
    {
        // 1e-3 relative on every non-zero parameter, 1e-3 absolute on the zero ones: a dense, generic Sigma_k.
        Mat k;
        s.model->getParams(k);
        Mat sd(k.rows, 1, CV_64F);
        for (int i = 0; i < k.rows; ++i)
            sd.at<double>(i) = 1e-3 * std::max(1.0, std::abs(k.at<double>(i)));
        s.errors.paramCov = Mat::diag(sd.mul(sd));
    }
    s.tri = Triangulator::create(s.model, s.errors.imagePointCov);
    return s;
}

void runMethod(benchmark::State& state, const Ptr<ErrorPropagator>& prop, int threads)
{
    const Setup s = makeSetup((int)state.range(0), state.range(1) != 0);
    setNumThreads(threads);
    for (auto _ : state)
    {
        PointUncertainty u = prop->propagatePoint(s.tri, s.p, s.errors);
        benchmark::DoNotOptimize(u.covariance.val[0]);
    }
    state.SetItemsProcessed(state.iterations());
    state.SetLabel(String(state.range(0) == 0 ? "paper-rig" : "paper-endoscope") +
                   (state.range(1) ? " +calibration error" : ""));
    setNumThreads(-1);
}

void BM_LinearizationPropagator_point(benchmark::State& state) { runMethod(state, LinearizationPropagator::create(), 1); }
void BM_UnscentedPropagator_point(benchmark::State& state) { runMethod(state, UnscentedPropagator::create(), 1); }
void BM_MonteCarloPropagator_point100k(benchmark::State& state)
{
    runMethod(state, MonteCarloPropagator::create(), -1);  // all cores
}

BENCHMARK(BM_LinearizationPropagator_point)->ArgsProduct({{0, 1}, {0, 1}});
BENCHMARK(BM_UnscentedPropagator_point)->ArgsProduct({{0, 1}, {0, 1}});
BENCHMARK(BM_MonteCarloPropagator_point100k)->ArgsProduct({{0, 1}, {0}})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
