// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The closed-form second derivatives of the linearization (LinearizationPropagator at a non-zero residual):
// the pinhole projection's Hessians by the world point (detail::ProjectionHessian, each coordinate's and a
// weighted sum's) against central differences of its analytic Jacobian, and the Hessian of the triangulation cost (TriangulationProblem::hessian()) against
// central differences of its analytic gradient Phi = Rx^T r, for both costs. Each tolerance is the central
// difference's own error: its truncation error estimated from the steps h and 2h (Richardson: the difference of
// the two is 3/4 of the larger one's h^2 term) plus its rounding error, eps s / h per entry with s the size of
// the terms that make up f (|f| for a Jacobian; for Phi = Rx^T r, whose terms cancel near the optimum,
// sum_a |Rx_a| (|r_a| + |W| |p_a|), the last the rounding of the residual's pixels), with a factor of 4 of margin; each test also checks that this tolerance is small against the Hessian, so that it can fail.
#include "test_precomp.hpp"

#include "projection_hessian.hpp"
#include "triangulation_problem.hpp"

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;

//! A two-view rig with every term of OpenCV's distortion (radial, rational, tangential, thin prism, tilt).
Ptr<ImageFormationModel> fullDistortionRig()
{
    const Matx33d K1(2100, 0.5, 790, 0, 2080, 610, 0, 0, 1), K2(2050, 0, 810, 0, 2060, 590, 0, 0, 1);
    const Mat D1 = (Mat_<double>(1, 14) << -0.21, 0.08, 1.2e-3, -7e-4, -0.02, 0.03, -0.01, 0.004, 1.5e-3, -3e-4,
                    8e-4, 2e-4, 0.012, -0.018);
    const Mat D2 = (Mat_<double>(1, 14) << 0.12, -0.05, -9e-4, 6e-4, 0.01, -0.02, 0.015, -0.002, -1e-3, 4e-4,
                    -6e-4, -1e-4, -0.009, 0.014);
    const Vec3d r(0.02, -0.1, 0.01), t(-200, 3, 5);
    return PinholeRigModel::create(K1, D1, K2, D2, Size(1600, 1200), r, t);
}

//! Central difference of f (m values) along coordinate k of x with step h, into d.
template <class F>
void centralDifference(const F& f, const Vec3d& x, int k, double h, int m, double* d)
{
    std::vector<double> fp(m), fm(m);
    Vec3d xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    ASSERT_TRUE(f(xp, fp.data()));
    ASSERT_TRUE(f(xm, fm.data()));
    for (int i = 0; i < m; ++i)
        d[i] = (fp[i] - fm[i]) / (2 * h);
}

/** Checks the 3x3 matrices hessian[c] (c < m) against central differences of the gradients f(x) (m x 3 values,
row c the gradient of component c) at x, with the tolerance of the file comment. */
template <class F>
void expectCentralDifferences(const F& f, const Vec3d& x, double h, int m, const Matx33d* hessian,
                              double gradScale, const std::string& what)
{
    std::vector<double> d1(3 * m), d2(3 * m);
    double hessScale = 0;
    for (int c = 0; c < m; ++c)
        hessScale = std::max(hessScale, cv::norm(hessian[c], NORM_INF));
    ASSERT_GT(hessScale, 0) << what;
    for (int k = 0; k < 3; ++k)
    {
        centralDifference(f, x, k, h, 3 * m, d1.data());
        centralDifference(f, x, k, 2 * h, 3 * m, d2.data());
        for (int c = 0; c < m; ++c)
            for (int j = 0; j < 3; ++j)
            {
                const double fd = d1[3 * c + j], truncation = 4.0 / 3 * std::abs(d2[3 * c + j] - fd);
                const double rounding = DBL_EPSILON * gradScale / h;
                const double tol = 4 * (truncation + rounding);
                EXPECT_LT(tol, 1e-5 * hessScale) << what << ": the difference is too coarse to check anything";
                EXPECT_NEAR(hessian[c](j, k), fd, tol) << what << ", d2/dx" << j << "dx" << k << " of component " << c;
            }
    }
}

TEST(StereoUncertainty_SecondDerivatives, pinholeProjectionHessianIsCentralDifferenceOfJacobian)
{
    const Ptr<ImageFormationModel> models[] = {builtinModel("paper-rig"), fullDistortionRig()};
    const Vec3d points[] = {Vec3d(0, 0, 1000), Vec3d(-300, 250, 1200), Vec3d(450, -380, 2500), Vec3d(100, 300, 3000)};
    for (const Ptr<ImageFormationModel>& model : models)
    {
        const cv::stereo_uncertainty::detail::ProjectionHessian* second = dynamic_cast<const cv::stereo_uncertainty::detail::ProjectionHessian*>(model.get());
        ASSERT_TRUE(second != 0);
        for (int view = 0; view < model->numViews(); ++view)
            for (const Vec3d& X : points)
            {
                Vec2d q;
                Matx23d J;
                ASSERT_EQ(STATUS_OK, model->projectPoint(view, X, q, &J));
                // Each coordinate's Hessian (unit weights); a weighted sum is the sum of the weighted Hessians.
                Matx33d H[2], Hw;
                ASSERT_EQ(STATUS_OK, second->projectPointHessian(view, X, Vec2d(1, 0), H[0]));
                ASSERT_EQ(STATUS_OK, second->projectPointHessian(view, X, Vec2d(0, 1), H[1]));
                ASSERT_EQ(STATUS_OK, second->projectPointHessian(view, X, Vec2d(0.7, -1.3), Hw));
                EXPECT_LE(cv::norm(Hw - (0.7 * H[0] - 1.3 * H[1]), NORM_INF), 1e-12 * cv::norm(Hw, NORM_INF));
                for (int c = 0; c < 2; ++c)
                    EXPECT_LE(cv::norm(H[c] - H[c].t(), NORM_INF), 1e-12 * cv::norm(H[c], NORM_INF));
                const auto jacobian = [&](const Vec3d& Y, double* out) {
                    Vec2d p;
                    Matx23d Jy;
                    if (model->projectPoint(view, Y, p, &Jy) != STATUS_OK)
                        return false;
                    std::copy(Jy.val, Jy.val + 6, out);
                    return true;
                };
                expectCentralDifferences(jacobian, X, 1e-4 * cv::norm(X), 2, H, cv::norm(J, NORM_INF),
                                         cv::format("view %d at (%g, %g, %g)", view, X[0], X[1], X[2]));
            }
        // Behind the view: projectPoint()'s status.
        Matx33d H;
        EXPECT_EQ(STATUS_BEHIND_VIEW, second->projectPointHessian(0, Vec3d(0, 0, -100), Vec2d(1, 1), H));
    }
}

TEST(StereoUncertainty_SecondDerivatives, projectionWithHessianIsProjectionAndHessianBitForBit)
{
    // The one-call form the cost's Hessian uses with a diagonal whitener (a radial-only view shares the work of
    // the two, another view calls them) gives the values of projectPoint() and projectPointHessian(), exactly.
    const Ptr<ImageFormationModel> models[] = {builtinModel("paper-rig"), fullDistortionRig()};
    const Vec3d points[] = {Vec3d(0, 0, 1000), Vec3d(-300, 250, 1200), Vec3d(450, -380, 2500), Vec3d(100, 300, 3000)};
    const Vec2d c(1 / 0.7, 1 / 1.3), offset(0.8, -1.9);
    for (const Ptr<ImageFormationModel>& model : models)
    {
        const cv::stereo_uncertainty::detail::ProjectionHessian* second = dynamic_cast<const cv::stereo_uncertainty::detail::ProjectionHessian*>(model.get());
        ASSERT_TRUE(second != 0);
        for (int view = 0; view < model->numViews(); ++view)
            for (const Vec3d& X : points)
            {
                Vec2d q, r;
                Matx23d J, Rx;
                Matx33d H, Hw;
                ASSERT_EQ(STATUS_OK, model->projectPoint(view, X, q, &J));
                const Vec2d observed = q + offset;
                ASSERT_EQ(STATUS_OK, second->projectPointWithHessian(view, X, observed, c, r, Rx, H));
                for (int a = 0; a < 2; ++a)
                {
                    EXPECT_EQ(r[a], c[a] * (q[a] - observed[a]));
                    for (int b = 0; b < 3; ++b)
                        EXPECT_EQ(Rx(a, b), c[a] * J(a, b));
                }
                ASSERT_EQ(STATUS_OK, second->projectPointHessian(view, X, Vec2d(c[0] * r[0], c[1] * r[1]), Hw));
                for (int a = 0; a < 9; ++a)
                    EXPECT_EQ(H.val[a], Hw.val[a]) << "view " << view << " X " << X;
            }
        Vec2d r;
        Matx23d Rx;
        Matx33d H;
        EXPECT_EQ(STATUS_BEHIND_VIEW, second->projectPointWithHessian(0, Vec3d(0, 0, -100), Vec2d(0, 0), c, r, Rx, H));
    }
}

//! Sigma_p with correlated coordinates within and across views (whitener not diagonal), and its whitener.
Mat correlatedWhitener(int n2)
{
    Mat S(n2, n2, CV_64F);
    for (int i = 0; i < n2; ++i)
        for (int j = 0; j < n2; ++j)
            S.at<double>(i, j) = (i == j ? 1.0 + 0.3 * i : 0.25) * (i / 2 == j / 2 || i == j ? 1.0 : 0.4);
    Mat L = S.clone();
    CV_Assert(cv::Cholesky(L.ptr<double>(), L.step, n2, 0, 0, 0));
    // cv::Cholesky leaves 1 / L_ii on the diagonal and L below it: W = L^-1 by forward substitution.
    Mat W = Mat::zeros(n2, n2, CV_64F);
    for (int c = 0; c < n2; ++c)
        for (int i = c; i < n2; ++i)
        {
            double s = i == c ? 1.0 : 0.0;
            for (int k = c; k < i; ++k)
                s -= L.at<double>(i, k) * W.at<double>(k, c);
            W.at<double>(i, c) = s * L.at<double>(i, i);
        }
    return W;
}

void expectCostHessian(const Ptr<ImageFormationModel>& model, int cost, const Mat& W, const Mat& P,
                       const std::string& what)
{
    const int n2 = 2 * model->numViews();
    const cv::stereo_uncertainty::detail::ProjectionHessian* second =
        dynamic_cast<const cv::stereo_uncertainty::detail::ProjectionHessian*>(model.get());
    ASSERT_TRUE(second != 0 || cost == COST_RAY_DISTANCE) << what;
    Triangulator::Params params;
    params.cost = cost;
    const Ptr<Triangulator> tri = Triangulator::create(model, noArray(), params);
    for (int i = 0; i < P.rows; ++i)
    {
        const double* p = P.ptr<double>(i);
        Vec3d xhat;
        ASSERT_EQ(STATUS_OK, tri->triangulatePoint(p, xhat));
        cv::stereo_uncertainty::detail::TriangulationProblem tp;
        ASSERT_EQ(STATUS_OK, tp.init(*model, cost, W, p));
        // At the estimate (a non-zero residual: noisy pixels) and away from it (a larger residual).
        for (const Vec3d& x : {xhat, xhat + Vec3d(2, -3, 25) * (1e-3 * xhat[2])})
        {
            std::vector<double> r(n2), Rx(3 * n2), r0(n2), Rx0(3 * n2);
            Matx33d H;
            ASSERT_EQ(1, tp.hessian(x, second, r.data(), Rx.data(), H)) << what;
            ASSERT_TRUE(tp.residual(x, r0.data(), Rx0.data()));
            for (int a = 0; a < n2; ++a)
                EXPECT_EQ(r0[a], r[a]) << what;
            for (int a = 0; a < 3 * n2; ++a)
                EXPECT_EQ(Rx0[a], Rx[a]) << what;
            const auto gradient = [&](const Vec3d& y, double* out) {
                std::vector<double> ry(n2), Ry(3 * n2);
                if (!tp.residual(y, ry.data(), Ry.data()))
                    return false;
                for (int b = 0; b < 3; ++b)
                {
                    out[b] = 0;
                    for (int a = 0; a < n2; ++a)
                        out[b] += Ry[3 * a + b] * ry[a];
                }
                return true;
            };
            double scale = 0;
            for (int b = 0; b < 3; ++b)
            {
                double s = 0;
                for (int a = 0; a < n2; ++a)
                    s += std::abs(Rx[3 * a + b]) * (std::abs(r[a]) + cv::norm(W, NORM_INF) * std::abs(p[a]));
                scale = std::max(scale, s);
            }
            expectCentralDifferences(gradient, x, 1e-5 * cv::norm(x), 1, &H, scale,
                                     cv::format("%s, point %d at z = %g", what.c_str(), i, x[2]));
        }
    }
}

TEST(StereoUncertainty_SecondDerivatives, costHessianIsCentralDifferenceOfGradient)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig"), full = fullDistortionRig();
    const Ptr<ImageFormationModel> endoscope = builtinModel("paper-endoscope");
    RNG rng(7);
    const auto noisy = [&](const ImageFormationModel& model, const std::vector<Vec3d>& X, double sigma) {
        Mat P((int)X.size(), 2 * model.numViews(), CV_64F);
        for (int i = 0; i < P.rows; ++i)
            for (int v = 0; v < model.numViews(); ++v)
            {
                Vec2d q;
                CV_Assert(model.projectPoint(v, X[i], q) == STATUS_OK);
                P.at<double>(i, 2 * v) = q[0] + rng.gaussian(sigma);
                P.at<double>(i, 2 * v + 1) = q[1] + rng.gaussian(sigma);
            }
        return P;
    };
    const std::vector<Vec3d> rigPoints = {Vec3d(0, 0, 1000), Vec3d(-250, 300, 1800), Vec3d(400, -350, 2900)};
    const std::vector<Vec3d> endoPoints = {Vec3d(0, 0, 10), Vec3d(-2, 1.5, 25), Vec3d(3, -2, 40)};
    const Mat Pr = noisy(*rig, rigPoints, 1.0), Pf = noisy(*full, rigPoints, 1.0), Pe = noisy(*endoscope, endoPoints, 0.3);
    const Mat I4 = Mat::eye(4, 4, CV_64F), W4 = correlatedWhitener(4);
    for (const int cost : {COST_REPROJECTION, COST_RAY_DISTANCE})
    {
        const std::string name = cost == COST_REPROJECTION ? "reprojection" : "ray distance";
        expectCostHessian(rig, cost, I4, Pr, "paper rig, " + name);
        expectCostHessian(rig, cost, W4, Pr, "paper rig, correlated Sigma_p, " + name);
        expectCostHessian(full, cost, W4, Pf, "full distortion, correlated Sigma_p, " + name);
    }
    expectCostHessian(endoscope, COST_RAY_DISTANCE, I4 / 0.3, Pe, "endoscope, ray distance");
    expectCostHessian(endoscope, COST_RAY_DISTANCE, W4, Pe, "endoscope, correlated Sigma_p, ray distance");
    // The prism's projection has no closed-form second derivatives: nothing computed (the linearization
    // differentiates its gradient numerically instead).
    cv::stereo_uncertainty::detail::TriangulationProblem tp;
    ASSERT_EQ(STATUS_OK, tp.init(*endoscope, COST_REPROJECTION, I4, Pe.ptr<double>(0)));
    std::vector<double> r(4), Rx(12);
    Matx33d H;
    EXPECT_TRUE(dynamic_cast<const cv::stereo_uncertainty::detail::ProjectionHessian*>(endoscope.get()) == 0);
    EXPECT_EQ(-1, tp.hessian(Vec3d(0, 0, 10), 0, r.data(), Rx.data(), H));
}

}  // namespace
}  // namespace opencv_test
