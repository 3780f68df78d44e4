// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Heap allocations on the per-point hot paths, counted by a replaced global operator new (every new,
// new[], std::vector, cv::AutoBuffer past its stack part, cv::Ptr and cv::Mat header (its UMatData) goes
// through it). A test binary of its own, so that the replacement affects nothing else. Each test warms the
// path up once (lazy one-time initializations are not per point), then counts over many points.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "opencv2/stereo_uncertainty.hpp"

namespace {
std::atomic<long long> g_allocations(0);

void* countedAllocation(std::size_t size)
{
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(size ? size : 1))
        return p;
    throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return countedAllocation(size); }
void* operator new[](std::size_t size) { return countedAllocation(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept
{
    try { return countedAllocation(size); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept
{
    try { return countedAllocation(size); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace cv;
using namespace cv::stereo_uncertainty;

//! Stacked image points of `count` points along the diagonal of a box every view sees, with sigma px of noise.
Mat imagePoints(const ImageFormationModel& model, const Vec3d& lo, const Vec3d& hi, double sigma, int count)
{
    RNG rng(7);
    Mat P(count, 2 * model.numViews(), CV_64F);
    for (int i = 0; i < count; ++i)
    {
        const Vec3d X = lo + (hi - lo) * ((i + 0.5) / count);
        for (int v = 0; v < model.numViews(); ++v)
        {
            Vec2d q;
            CV_Assert(model.projectPoint(v, X, q) == STATUS_OK);
            P.at<double>(i, 2 * v) = q[0] + rng.gaussian(sigma);
            P.at<double>(i, 2 * v + 1) = q[1] + rng.gaussian(sigma);
        }
    }
    return P;
}

//! Allocations made by triangulatePoint over all rows of P (after one warm-up call); every point must succeed.
long long triangulationAllocations(const Triangulator& tri, const Mat& P, bool fromGuess)
{
    Vec3d x, guess;
    EXPECT_EQ(STATUS_OK, tri.triangulatePoint(P.ptr<double>(0), guess));
    const long long before = g_allocations.load();
    for (int i = 0; i < P.rows; ++i)
        EXPECT_EQ(STATUS_OK, tri.triangulatePoint(P.ptr<double>(i), x, fromGuess ? &guess : 0)) << i;
    return g_allocations.load() - before;
}

Ptr<Triangulator> triangulator(const Ptr<ImageFormationModel>& model, int cost, int solver, double sigma)
{
    Triangulator::Params params;
    params.cost = cost;
    params.solver = solver;
    return Triangulator::create(model, Mat(1, 1, CV_64F, Scalar(sigma * sigma)), params);
}

TEST(StereoUncertainty_Allocations, counterSeesLMSolverAllocations)
{
    // The reference solver allocates (its callback, cv::LMSolver and Mats) on every point: the counter works.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Mat P = imagePoints(*rig, Vec3d(-300, -300, 1000), Vec3d(500, 300, 3000), 1.0, 100);
    EXPECT_GE(triangulationAllocations(*triangulator(rig, COST_REPROJECTION, SOLVER_LMSOLVER, 1.0), P, false), P.rows);
}

TEST(StereoUncertainty_Allocations, fixedSizeTriangulationOfPinholeRigAllocatesNothing)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Mat P = imagePoints(*rig, Vec3d(-300, -300, 1000), Vec3d(500, 300, 3000), 1.0, 1000);
    for (int cost : {COST_REPROJECTION, COST_RAY_DISTANCE})
        for (bool fromGuess : {false, true})
            EXPECT_EQ(0, triangulationAllocations(*triangulator(rig, cost, SOLVER_FIXED_SIZE, 1.0), P, fromGuess))
                << "cost " << cost << (fromGuess ? " from a guess" : " from the midpoint");
}

TEST(StereoUncertainty_Allocations, fixedSizeTriangulationOfPrismAllocatesNothing)
{
    const Ptr<ImageFormationModel> endoscope = builtinModel("paper-endoscope");
    const Mat P = imagePoints(*endoscope, Vec3d(-5, -5, 10), Vec3d(5, 5, 40), 0.3, 300);
    for (bool fromGuess : {false, true})
        EXPECT_EQ(0, triangulationAllocations(*triangulator(endoscope, COST_RAY_DISTANCE, SOLVER_FIXED_SIZE, 0.3), P,
                                              fromGuess))
            << (fromGuess ? "from a guess" : "from the midpoint");
}

}  // namespace
