// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The yardstick of every speed figure of the module (issue #12): OpenCV's linear triangulation,
// cv::undistortPoints on each view and then cv::triangulatePoints (DLT), of the same 2*10^4 noisy points of
// the paper rig (fixed seed), timed in the same process just before and just after each benchmark's loop.
// A benchmark calls reportRatioToDlt() after its loop: the counter `xDLT` is its time per item divided by
// the DLT's time per point (the median of the runs before and after), `DLT_ns` that DLT time. On a shared
// machine the ratio is the figure to quote: both sides see the same load.
//
// Single-threaded benchmarks measure thread CPU time (Google Benchmark's default) and so does the DLT
// reference; benchmarks with ->UseRealTime() (parallel ones) compare wall time with the DLT's wall time.
#ifndef OPENCV_STEREO_UNCERTAINTY_PERF_DLT_REFERENCE_HPP
#define OPENCV_STEREO_UNCERTAINTY_PERF_DLT_REFERENCE_HPP

#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <vector>

#include "opencv2/calib3d.hpp"
#include "opencv2/stereo_uncertainty.hpp"

namespace su_perf {

using namespace cv;
using namespace cv::stereo_uncertainty;

//! Number of points of the DLT reference (and of the point sets the benchmarks cycle through).
const int kReferencePoints = 20000;

/** Noisy stacked image points (u0, v0, u1, v1, ...) of `count` points spread over a box that every view of the
model sees, sigma px of Gaussian noise on each coordinate; fixed seed. */
inline Mat noisyImagePoints(const ImageFormationModel& model, const Vec3d& lo, const Vec3d& hi, double sigma,
                            int count, uint64 seed)
{
    RNG rng(seed);
    const int n2 = 2 * model.numViews();
    Mat P(count, n2, CV_64F);
    for (int i = 0; i < count;)
    {
        // In sequence (last first, the order g++ evaluated the former arguments in): the same with any compiler.
        const double z = rng.uniform(lo[2], hi[2]), y = rng.uniform(lo[1], hi[1]), x = rng.uniform(lo[0], hi[0]);
        const Vec3d X(x, y, z);
        bool seen = true;
        for (int v = 0; v < model.numViews() && seen; ++v)
        {
            Vec2d q;
            seen = model.projectPoint(v, X, q) == STATUS_OK && model.isInImage(v, Point2d(q[0], q[1]));
            P.at<double>(i, 2 * v) = q[0] + rng.gaussian(sigma);
            P.at<double>(i, 2 * v + 1) = q[1] + rng.gaussian(sigma);
        }
        i += seen ? 1 : 0;
    }
    return P;
}

//! The paper rig and its reference points: the working volume z 1000..3000 mm, sigma_p = 1 px.
struct RigReference
{
    Ptr<PinholeRigModel> rig;
    Mat P;  //!< kReferencePoints x 4, (u0, v0, u1, v1), px
};

inline const RigReference& rigReference()
{
    static const RigReference ref = [] {
        RigReference r;
        r.rig = builtinModel("paper-rig").dynamicCast<PinholeRigModel>();
        CV_Assert(r.rig);
        r.P = noisyImagePoints(*r.rig, Vec3d(-300, -400, 1000), Vec3d(500, 400, 3000), 1.0, kReferencePoints, 2018);
        return r;
    }();
    return ref;
}

inline double clockSeconds(bool wall)
{
    timespec ts;
    clock_gettime(wall ? CLOCK_MONOTONIC : CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/** Times `runs` runs of cv::undistortPoints x 2 + cv::triangulatePoints on all reference points on the calling
thread (OpenCV on one thread), appending each run's seconds per point. */
inline void timeDlt(int runs, bool wall, std::vector<double>& secondsPerPoint)
{
    const RigReference& ref = rigReference();
    const Mat p1 = ref.P.colRange(0, 2).clone().reshape(2), p2 = ref.P.colRange(2, 4).clone().reshape(2);
    Mat R, t;
    ref.rig->getPose(1, R, t);
    Mat P1 = Mat::eye(3, 4, CV_64F), P2(3, 4, CV_64F);
    R.copyTo(P2.colRange(0, 3));
    t.copyTo(P2.col(3));
    const Mat K1 = ref.rig->cameraMatrix(0), D1 = ref.rig->distCoeffs(0);
    const Mat K2 = ref.rig->cameraMatrix(1), D2 = ref.rig->distCoeffs(1);
    const int threads = getNumThreads();
    setNumThreads(1);
    Mat n1, n2, X4;
    for (int r = 0; r < runs; ++r)
    {
        const double t0 = clockSeconds(wall);
        undistortPoints(p1, n1, K1, D1);
        undistortPoints(p2, n2, K2, D2);
        cv::triangulatePoints(P1, P2, n1, n2, X4);
        benchmark::DoNotOptimize(X4.data);
        secondsPerPoint.push_back((clockSeconds(wall) - t0) / ref.P.rows);
    }
    setNumThreads(threads);
}

inline double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/** Brackets a benchmark's loop with DLT timings: construct it just before the loop, call report() just after
it with the number of items (points, or Monte Carlo runs) the loop processed. */
class DltReference
{
public:
    //! wall: the benchmark uses ->UseRealTime(); otherwise it measures its thread's CPU time.
    explicit DltReference(bool wall = false) : wall_(wall) { timeDlt(kRuns, wall_, runs_); }

    void report(benchmark::State& state, int64_t items)
    {
        timeDlt(kRuns, wall_, runs_);
        const double dlt = median(runs_);
        state.counters["DLT_ns"] = benchmark::Counter(1e9 * dlt);
        // kIsRate divides by the measured time, kInvert turns it into time / (items * dlt): the ratio.
        state.counters["xDLT"] =
            benchmark::Counter((double)items * dlt, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
        state.SetItemsProcessed(items);
    }

private:
    static const int kRuns = 3;
    bool wall_;
    std::vector<double> runs_;
};

}  // namespace su_perf

#endif  // OPENCV_STEREO_UNCERTAINTY_PERF_DLT_REFERENCE_HPP
