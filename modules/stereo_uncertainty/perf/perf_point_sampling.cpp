// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Point sampling (its default 4096 randomized quasi-Monte Carlo samples of the UT's points through r) beside a 10^5-sample Monte Carlo of the same
// measurement, both on all cores: the skewed segments of the reproduction, the endoscope's 1 mm x-segment at
// z = 40 mm (sigma_p = 0.3 px) and the rig's 10 mm x-segment at z = 3 m (sigma_p = 1 px); Arg(1) adds the
// calibration error of samples/data (SU_DATA_DIR, default samples/data: run from the repository's root).
// Items per second = measurements per second; the counter xDLT (perf_dlt_reference.hpp) is the time of one
// measurement in units of OpenCV's DLT triangulation of one point, timed in the same run (wall time, as the
// benchmarks): the ratio of point sampling's xDLT to Monte Carlo's is the figure to quote on a shared machine.
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "opencv2/stereo_uncertainty.hpp"
#include "perf_dlt_reference.hpp"

using namespace cv;
using namespace cv::stereo_uncertainty;

namespace {

struct Setup
{
    Ptr<Triangulator> tri;
    Mat imagePoints, truePoints;
    InputErrors errors;
    std::string label;
};

Setup makeSetup(bool endoscope, bool calibrationError)
{
    const char* dir = std::getenv("SU_DATA_DIR");
    const std::string data = dir ? dir : "samples/data";
    Setup s;
    const Calibration c = readCalibration(endoscope ? "paper-endoscope" : data + "/paper_rig.yml");
    const double z = endoscope ? 40 : 3000, h = endoscope ? 0.5 : 5, sigmaP = endoscope ? 0.3 : 1;
    const Vec3d X[2] = {Vec3d(-h, 0, z), Vec3d(h, 0, z)};
    s.imagePoints.create(2, 4, CV_64F);
    s.truePoints.create(2, 3, CV_64F);
    for (int j = 0; j < 2; ++j)
    {
        for (int v = 0; v < 2; ++v)
        {
            Vec2d q;
            CV_Assert(c.model->projectPoint(v, X[j], q) == STATUS_OK);
            s.imagePoints.at<double>(j, 2 * v) = q[0];
            s.imagePoints.at<double>(j, 2 * v + 1) = q[1];
        }
        for (int a = 0; a < 3; ++a)
            s.truePoints.at<double>(j, a) = X[j][a];
    }
    s.errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(sigmaP * sigmaP));
    if (calibrationError)
        s.errors.paramCov = endoscope ? readParamCovariance(data + "/paper_endoscope_calib_std.yml", c.model)
                                      : c.paramCovariance;
    s.tri = Triangulator::create(c.model, s.errors.imagePointCov);
    s.label = std::string(endoscope ? "paper-endoscope 1 mm x-segment, z = 40 mm" : "paper-rig 10 mm x-segment, z = 3 m") +
              (calibrationError ? ", calibration error" : "");
    return s;
}

void run(benchmark::State& state, const Ptr<ErrorPropagator>& prop, bool endoscope)
{
    const Setup s = makeSetup(endoscope, state.range(0) != 0);
    const Ptr<MeasurementPropagator> mp = MeasurementPropagator::create(prop);
    const Ptr<Measurement> length = SegmentLength::create();
    su_perf::DltReference dlt(true);
    for (auto _ : state)
    {
        MeasurementUncertainty u = mp->estimate(s.tri, length, s.imagePoints, s.errors, s.truePoints);
        CV_Assert(u.status == STATUS_OK);
        benchmark::DoNotOptimize(u.interval.upper);
    }
    dlt.report(state, state.iterations());
    state.SetLabel(s.label);
}

Ptr<ErrorPropagator> monteCarlo()
{
    MonteCarloPropagator::Params p;
    p.numSamples = 100000;
    return MonteCarloPropagator::create(p);
}

void BM_PointSampling_endoscopeSegment(benchmark::State& state) { run(state, PointSamplingPropagator::create(), true); }
void BM_PointSampling_rigSegment(benchmark::State& state) { run(state, PointSamplingPropagator::create(), false); }
void BM_MonteCarlo1e5_endoscopeSegment(benchmark::State& state) { run(state, monteCarlo(), true); }
void BM_MonteCarlo1e5_rigSegment(benchmark::State& state) { run(state, monteCarlo(), false); }

BENCHMARK(BM_PointSampling_endoscopeSegment)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PointSampling_rigSegment)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MonteCarlo1e5_endoscopeSegment)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MonteCarlo1e5_rigSegment)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
