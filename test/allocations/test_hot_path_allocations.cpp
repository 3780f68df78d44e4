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

TEST(StereoUncertainty_Allocations, singlePointPropagationTakesTheDirectPaths)
{
    // propagatePoint() of one point without calibration error and with the triangulator's own Sigma_p takes the
    // linearization's and the UT's direct paths (no PointSetProblem, no Mat). The tests of those paths compare them
    // bit for bit with propagatePoints(), which a direct path that always declined would pass as well: here the
    // direct paths allocate nothing per point, the general path (the same points through propagatePoints())
    // allocates on every point, so a declined direct path fails this.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat P = imagePoints(*rig, Vec3d(-300, -300, 1000), Vec3d(500, 300, 3000), 1.0, 200);
    for (const Ptr<ErrorPropagator>& prop : {Ptr<ErrorPropagator>(LinearizationPropagator::create()),
                                             Ptr<ErrorPropagator>(UnscentedPropagator::create())})
    {
        SCOPED_TRACE(prop->getDefaultName());
        const InputErrors errors;
        ASSERT_EQ(STATUS_OK, prop->propagatePoint(tri, P.row(0), errors).status);  // warm-up
        ASSERT_EQ(STATUS_OK, prop->propagatePoints(tri, P.row(0), errors).status);
        long long direct = 0, general = 0;
        for (int i = 0; i < P.rows; ++i)
        {
            long long before = g_allocations.load();
            const PointUncertainty u = prop->propagatePoint(tri, P.row(i), errors);
            direct += g_allocations.load() - before;
            EXPECT_EQ(STATUS_OK, u.status) << i;
            before = g_allocations.load();
            const PointSetUncertainty s = prop->propagatePoints(tri, P.row(i), errors);
            general += g_allocations.load() - before;
            EXPECT_EQ(STATUS_OK, s.status) << i;
        }
        EXPECT_EQ(0, direct);
        EXPECT_GE(general, P.rows);  // the counter sees the general path
    }
}

/** The bytes of cv::Mat data alive, and their peak: a MatAllocator that delegates to OpenCV's standard one and
counts (Mat data goes through cv::fastMalloc, not operator new). Installed as the default allocator for one
test; Mats it allocated return to it when released (UMatData::currAllocator), so it lives for the program. */
class PeakMatAllocator CV_FINAL : public MatAllocator
{
public:
    UMatData* allocate(int dims, const int* sizes, int type, void* data, size_t* step, AccessFlag flags,
                       UMatUsageFlags usage) const CV_OVERRIDE
    {
        UMatData* u = base()->allocate(dims, sizes, type, data, step, flags, usage);
        if (u)
        {
            u->currAllocator = this;
            if (!data)
                add((long long)u->size);
        }
        return u;
    }
    bool allocate(UMatData* u, AccessFlag flags, UMatUsageFlags usage) const CV_OVERRIDE
    {
        return base()->allocate(u, flags, usage);
    }
    void deallocate(UMatData* u) const CV_OVERRIDE
    {
        if (u && !(u->flags & UMatData::USER_ALLOCATED))
            add(-(long long)u->size);
        base()->deallocate(u);
    }
    //! Starts a measurement: the peak from now on, above the bytes alive now.
    void resetPeak() const { peak_.store(alive_.load()); start_ = alive_.load(); }
    long long peakAboveStart() const { return peak_.load() - start_; }

private:
    static MatAllocator* base() { return Mat::getStdAllocator(); }
    void add(long long bytes) const
    {
        const long long now = alive_.fetch_add(bytes) + bytes;
        long long p = peak_.load();
        while (now > p && !peak_.compare_exchange_weak(p, now)) {}
    }
    mutable std::atomic<long long> alive_{0}, peak_{0};
    mutable long long start_ = 0;
};

TEST(StereoUncertainty_Allocations, monteCarloHoldsItsSamplesOnce)
{
    // Monte Carlo keeps the N x d samples once (d = 3 for a point): the peak of Mat data during a propagation is
    // at most the samples, their N squared Mahalanobis distances (the Kolmogorov-Smirnov check) and one batch of
    // slack for everything small. Holding them twice (a copy of the good rows, or the batches concatenated) needs
    // at least 2 N d doubles. Adaptive mode (samples in batches) and fixed mode (one block), keepSamples off.
    static PeakMatAllocator counter;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Mat P = imagePoints(*rig, Vec3d(0, 0, 1000), Vec3d(0, 0, 1000), 0.0, 1);
    MonteCarloPropagator::Params adaptive;
    adaptive.tolerance = 0.05;  // mm: about 10 batches of 10^4 (sigma_z ~ 1.7 mm)
    adaptive.batchSize = 10000;
    adaptive.maxSamples = 1000000;
    MonteCarloPropagator::Params fixed;
    fixed.numSamples = 200000;
    for (const MonteCarloPropagator::Params& mp : {adaptive, fixed})
    {
        const Ptr<ErrorPropagator> mc = MonteCarloPropagator::create(mp);
        mc->propagatePoint(tri, P, InputErrors());  // warm-up
        MatAllocator* const before = Mat::getDefaultAllocator();
        Mat::setDefaultAllocator(&counter);
        counter.resetPeak();
        const PointUncertainty u = mc->propagatePoint(tri, P, InputErrors());
        const long long peak = counter.peakAboveStart();
        Mat::setDefaultAllocator(before);
        ASSERT_EQ(STATUS_OK, u.status);
        const long long n = u.monteCarlo.numSamples, batch = mp.tolerance > 0 ? mp.batchSize : 0;
        SCOPED_TRACE(cv::format("%lld samples%s", n, mp.tolerance > 0 ? " (adaptive)" : ""));
        if (mp.tolerance > 0)
        {
            EXPECT_GE(n, 5 * mp.batchSize);
        }
        const long long samples = n * 3 * (long long)sizeof(double);
        EXPECT_GE(peak, samples);  // the counter sees the samples
        EXPECT_LE(peak, samples + n * (long long)sizeof(double) + std::max(batch, 1000LL) * 3 * (long long)sizeof(double));
    }
}

}  // namespace
