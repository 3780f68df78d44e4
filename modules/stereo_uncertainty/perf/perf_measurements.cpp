// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Time per measurement of the paper's segment (section 3: r = 1 mm x-segment on paper-endoscope, sigma_p = 0.3
// px; Arg = z in mm) for the UT of r, UT + interval analysis, the exact ellipsoid range (UT points) and Monte
// Carlo with 10^4 samples (all cores). Items per second = measurements per second.
#include <benchmark/benchmark.h>

#include "opencv2/stereo_uncertainty.hpp"

using namespace cv;
using namespace cv::stereo_uncertainty;

namespace {

struct Setup
{
    Ptr<Triangulator> tri;
    Ptr<Measurement> segment;
    Mat imagePoints, truePoints;
    InputErrors errors;
};

Setup makeSetup(double z)
{
    Setup s;
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const Vec3d X[2] = {Vec3d(-0.5, 0, z), Vec3d(0.5, 0, z)};
    s.imagePoints.create(2, 4, CV_64F);
    s.truePoints.create(2, 3, CV_64F);
    for (int j = 0; j < 2; ++j)
    {
        for (int v = 0; v < 2; ++v)
        {
            Vec2d q;
            CV_Assert(endo->projectPoint(v, X[j], q) == STATUS_OK);
            s.imagePoints.at<double>(j, 2 * v) = q[0];
            s.imagePoints.at<double>(j, 2 * v + 1) = q[1];
        }
        for (int a = 0; a < 3; ++a)
            s.truePoints.at<double>(j, a) = X[j][a];
    }
    s.errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(0.09));
    s.tri = Triangulator::create(endo, s.errors.imagePointCov);
    s.segment = SegmentLength::create();
    return s;
}

void run(benchmark::State& state, const Ptr<ErrorPropagator>& prop, int analysis, int threads)
{
    const Setup s = makeSetup((double)state.range(0));
    MeasurementPropagator::Params p;
    p.analysis = analysis;
    const Ptr<MeasurementPropagator> mp = MeasurementPropagator::create(prop, p);
    setNumThreads(threads);
    for (auto _ : state)
    {
        MeasurementUncertainty u = mp->estimate(s.tri, s.segment, s.imagePoints, s.errors, s.truePoints);
        benchmark::DoNotOptimize(u.interval.upper);
    }
    state.SetItemsProcessed(state.iterations());
    state.SetLabel("paper-endoscope x-segment 1 mm, z = " + std::to_string(state.range(0)) + " mm");
    setNumThreads(-1);
}

void BM_UnscentedPropagator_segmentLength(benchmark::State& state)
{
    run(state, UnscentedPropagator::create(), ANALYSIS_MOMENTS, 1);
}
void BM_IntervalUnscented_segmentLength(benchmark::State& state)
{
    run(state, UnscentedPropagator::create(), ANALYSIS_INTERVAL, 1);
}
void BM_EllipsoidRange_segmentLength(benchmark::State& state)
{
    run(state, UnscentedPropagator::create(), ANALYSIS_ELLIPSOID, 1);
}
void BM_MonteCarlo_segmentLength(benchmark::State& state)
{
    MonteCarloPropagator::Params mp;
    mp.numSamples = 10000;
    run(state, MonteCarloPropagator::create(mp), ANALYSIS_MOMENTS, -1);  // all cores
}

BENCHMARK(BM_UnscentedPropagator_segmentLength)->Arg(10)->Arg(40);
BENCHMARK(BM_IntervalUnscented_segmentLength)->Arg(10)->Arg(40);
BENCHMARK(BM_EllipsoidRange_segmentLength)->Arg(10)->Arg(40);
BENCHMARK(BM_MonteCarlo_segmentLength)->Arg(10)->Arg(40)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
