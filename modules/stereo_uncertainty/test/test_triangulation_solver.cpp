// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The two minimizers of the triangulation cost (Triangulator::Params::solver): the fixed-size
// Levenberg-Marquardt and cv::LMSolver find the same optimum, and the fixed-size one rejects a trial step
// where the cost is undefined instead of failing the point.
#include "test_precomp.hpp"

#include "triangulation_problem.hpp"

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;

// The solvers must agree to this (mm), the requirement. Both stop on a step of 1e-12 (1 + |x|)
// (at most 3e-9 mm here) while converging linearly at a rate of the order of the residual curvature (small
// at 1 px noise), so the distance of each to the exact optimum is far below the last step.
const double kSolversAgreeMm = 1e-9;

//! Noisy stacked image points (sigma px) of `count` random points of a box that every view sees; fixed seed.
Mat noisyImagePoints(const ImageFormationModel& model, const Vec3d& lo, const Vec3d& hi, double sigma, int count,
                     uint64 seed)
{
    RNG rng(seed);
    const int n2 = 2 * model.numViews();
    Mat P(0, n2, CV_64F);
    std::vector<double> row(n2);
    while (P.rows < count)
    {
        // In sequence (last first, the order g++ evaluated the former arguments in): the same with any compiler.
        const double z = rng.uniform(lo[2], hi[2]), y = rng.uniform(lo[1], hi[1]), x = rng.uniform(lo[0], hi[0]);
        const Vec3d X(x, y, z);
        bool seen = true;
        for (int v = 0; v < model.numViews() && seen; ++v)
        {
            Vec2d q;
            seen = model.projectPoint(v, X, q) == STATUS_OK && model.isInImage(v, Point2d(q[0], q[1]));
            row[2 * v] = q[0] + rng.gaussian(sigma);
            row[2 * v + 1] = q[1] + rng.gaussian(sigma);
        }
        if (seen)
            P.push_back(Mat(row).reshape(1, 1));
    }
    return P;
}

Ptr<Triangulator> triangulatorWith(const Ptr<ImageFormationModel>& model, int cost, int solver, double sigma)
{
    Triangulator::Params params;
    params.cost = cost;
    params.solver = solver;
    return Triangulator::create(model, Mat(1, 1, CV_64F, Scalar(sigma * sigma)), params);
}

void expectSolversAgree(const Ptr<ImageFormationModel>& model, int cost, const Mat& P, double sigma)
{
    const Ptr<Triangulator> fixed = triangulatorWith(model, cost, SOLVER_FIXED_SIZE, sigma);
    const Ptr<Triangulator> lm = triangulatorWith(model, cost, SOLVER_LMSOLVER, sigma);
    double worst = 0;
    int compared = 0;
    for (int i = 0; i < P.rows; ++i)
    {
        Vec3d xf, xl;
        const int sf = fixed->triangulatePoint(P.ptr<double>(i), xf);
        const int sl = lm->triangulatePoint(P.ptr<double>(i), xl);
        // cv::LMSolver may fail a point whose trial step is undefined (see overshootBehindViewIsRejected); the
        // fixed-size solver must succeed wherever LMSolver does.
        if (sl != STATUS_OK)
            continue;
        ASSERT_EQ(STATUS_OK, sf) << "point " << i;
        worst = std::max(worst, cv::norm(xf - xl, NORM_INF));
        ++compared;
    }
    EXPECT_GT(compared, 0.99 * P.rows);
    EXPECT_LE(worst, kSolversAgreeMm);
}

TEST(StereoUncertainty_TriangulationSolver, fixedSizeCholeskyIsCvCholeskyBitForBit)
{
    // detail::solveCholesky3 writes out cv::Cholesky's algorithm for 3x3: on random normal equations of every
    // scale (and on indefinite ones) it must give the same verdict and the same solution, bit for bit.
    RNG rng(31);
    int solved = 0;
    for (int trial = 0; trial < 20000; ++trial)
    {
        Matx33d J;
        for (int i = 0; i < 9; ++i)
            J.val[i] = rng.gaussian(1.0) * std::pow(10.0, rng.uniform(-4, 4));
        Matx33d A = J.t() * J;
        if (trial % 7 == 0)
            A(1, 1) = -A(1, 1);  // indefinite: both must fail
        const Vec3d b(rng.gaussian(1.0), rng.gaussian(100.0), rng.gaussian(1e-3));
        Vec3d x;
        const bool fast = cv::stereo_uncertainty::detail::solveCholesky3(A, b, x);
        Matx33d Ac = A;
        Vec3d bc = b;
        const bool general = cv::Cholesky(Ac.val, 3 * sizeof(double), 3, bc.val, sizeof(double), 1);
        ASSERT_EQ(general, fast) << "trial " << trial;
        if (general)
        {
            ++solved;
            for (int a = 0; a < 3; ++a)
                ASSERT_EQ(bc[a], x[a]) << "trial " << trial << " component " << a;
        }
    }
    EXPECT_GT(solved, 10000);
}

TEST(StereoUncertainty_TriangulationSolver, solversAgreeOnPaperRig)
{
    // The rig's working volume (z 1000..3000 mm), sigma_p = 1 px: both costs.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Mat P = noisyImagePoints(*rig, Vec3d(-300, -400, 1000), Vec3d(500, 400, 3000), 1.0, 2000, 12);
    expectSolversAgree(rig, COST_REPROJECTION, P, 1.0);
    expectSolversAgree(rig, COST_RAY_DISTANCE, P, 1.0);
}

TEST(StereoUncertainty_TriangulationSolver, solversAgreeOnPaperEndoscope)
{
    // The endoscope's working volume (z 10..40 mm), sigma_p = 0.3 px: its natural cost, eq. (6).
    const Ptr<ImageFormationModel> endoscope = builtinModel("paper-endoscope");
    const Mat P = noisyImagePoints(*endoscope, Vec3d(-5, -5, 10), Vec3d(5, 5, 40), 0.3, 500, 13);
    expectSolversAgree(endoscope, COST_RAY_DISTANCE, P, 0.3);
    // The 2*10^4 points of perf_triangulation's prismRayDistance benchmark (su_perf::noisyImagePoints, seed 2019),
    // whose failure counts over the iterations (55 fixed-size, 3 cv::LMSolver) looked like a difference of the
    // solvers: both fail the same single point (STATUS_WRONG_CHANNEL) and agree everywhere else.
    const Mat perfP = noisyImagePoints(*endoscope, Vec3d(-5, -5, 10), Vec3d(5, 5, 40), 0.3, 20000, 2019);
    expectSolversAgree(endoscope, COST_RAY_DISTANCE, perfP, 0.3);
}

TEST(StereoUncertainty_TriangulationSolver, overshootBehindViewIsRejected)
{
    // Noise-free pixels of (100, 0, 2000) mm, started far beyond the point and off to the side: the first
    // Gauss-Newton step of the reprojection cost from there overshoots behind the cameras, where the cost is
    // undefined. A solver with proper step rejection raises the damping and goes on to the optimum.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Vec3d X(100, 0, 2000), guess(-500, 0, 5000);
    double p[4];
    for (int v = 0; v < 2; ++v)
    {
        Vec2d q;
        ASSERT_EQ(STATUS_OK, rig->projectPoint(v, X, q));
        p[2 * v] = q[0];
        p[2 * v + 1] = q[1];
    }
    Vec3d x;
    ASSERT_EQ(STATUS_OK, Triangulator::create(rig)->triangulatePoint(p, x, &guess));  // the default solver
    EXPECT_LT(cv::norm(x - X, NORM_INF), 1e-8);
    // The case is an overshoot: cv::LMSolver stops at the undefined trial step and fails the point.
    EXPECT_EQ(STATUS_BEHIND_VIEW, triangulatorWith(rig, COST_REPROJECTION, SOLVER_LMSOLVER, 1.0)->triangulatePoint(p, x, &guess));
}

TEST(StereoUncertainty_TriangulationSolver, badSolverNamesTheArgument)
{
    Triangulator::Params bad;
    bad.solver = 2;
    try
    {
        Triangulator::create(builtinModel("paper-rig"), noArray(), bad);
        ADD_FAILURE() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string::npos, e.err.find("params.solver")) << e.err;
    }
}

}  // namespace
}  // namespace opencv_test
