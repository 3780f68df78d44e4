// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The error budget: shares that sum to the linearized variance, groups whose removal lowers the variance by
// exactly their share (checked against LinearizationPropagator with that group's covariance set to zero),
// and sensitivities in mrcal's units checked by central differences of the triangulation.
#include "test_precomp.hpp"

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;

int groupOf(const ErrorBudget& b, const std::string& name)
{
    for (size_t g = 0; g < b.groups.size(); ++g)
        if (b.groups[g] == name)
            return (int)g;
    return -1;
}

//! Sigma_k with the parameters of budget group g set to zero.
cv::Mat withoutGroup(const ErrorBudget& b, const cv::Mat& covK, int g)
{
    cv::Mat c = covK.clone();
    const int n2 = (int)b.inputs.size() - covK.rows;
    for (int i = 0; i < covK.rows; ++i)
        if (b.inputGroups[n2 + i] == g)
        {
            c.row(i).setTo(0);
            c.col(i).setTo(0);
        }
    return c;
}

//! Sum of the groups' variances and the correlation term equal the total; the total is the propagator's.
void expectSharesSumToTotal(const ErrorBudget& b, const cv::Mat& linearVariance)
{
    ASSERT_EQ(b.status, STATUS_OK);
    for (int a = 0; a < b.total.cols; ++a)
    {
        const double total = b.total.at<double>(a);
        double sum = b.correlation.at<double>(a), shares = 0;
        for (int g = 0; g < b.variances.rows; ++g)
        {
            sum += b.variances.at<double>(g, a);
            shares += b.shares.at<double>(g, a);
        }
        EXPECT_NEAR(sum, total, 1e-9 * total) << b.outputs[a];
        EXPECT_NEAR(total, linearVariance.at<double>(a), 1e-9 * total) << b.outputs[a];
        EXPECT_NEAR(shares + b.correlation.at<double>(a) / total, 1.0, 1e-9) << b.outputs[a];
    }
}

TEST(StereoUncertainty_ErrorBudget, rigSharesSumToTheLinearizedVarianceAndRemovingAGroupLowersItByItsShare)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);  // weights: identity, whatever the errors
    const Vec3d X(150, -80, 1800);
    InputErrors errors;
    // Different, anisotropic noise in the two views (each view's block 2 x 2, views independent).
    errors.imagePointCov = (cv::Mat_<double>(4, 2) << 0.09, 0.02, 0.02, 0.16, 0.25, -0.03, -0.03, 0.04);
    errors.paramCov = su_test::rigCalibrationCov(*rig);
    const ErrorBudget b = computeErrorBudget(tri, Matx13d(X[0], X[1], X[2]), errors);
    ASSERT_EQ(b.status, STATUS_OK);
    ASSERT_EQ(b.outputs, std::vector<cv::String>({"x", "y", "z"}));
    EXPECT_EQ(b.outputUnit, "mm");
    const std::vector<cv::String> expected = {"view0.image", "view1.image", "view0.intrinsics", "view0.distortion",
                                              "view0.pose", "view1.intrinsics", "view1.distortion", "view1.pose"};
    ASSERT_EQ(b.groups, expected);

    const cv::Mat p = su_test::imagePointsInEveryView(*rig, cv::Mat(Matx13d(X[0], X[1], X[2])));
    ASSERT_FALSE(p.empty());
    const Ptr<LinearizationPropagator> lin = LinearizationPropagator::create();
    const PointUncertainty full = lin->propagatePoint(tri, p, errors, X);
    ASSERT_EQ(full.status, STATUS_OK);
    const cv::Mat fullVar = (cv::Mat_<double>(1, 3) << full.covariance(0, 0), full.covariance(1, 1), full.covariance(2, 2));
    expectSharesSumToTotal(b, fullVar);
    // No group is correlated with another here: the correlation term vanishes.
    for (int a = 0; a < 3; ++a)
        EXPECT_LE(std::abs(b.correlation.at<double>(a)), 1e-12 * b.total.at<double>(a));

    // Every calibration group: zero its covariance, the propagator's variance drops by exactly its budget term.
    for (int g = 2; g < (int)b.groups.size(); ++g)
    {
        InputErrors e = errors;
        e.paramCov = withoutGroup(b, errors.paramCov, g);
        const PointUncertainty u = lin->propagatePoint(tri, p, e, X);
        ASSERT_EQ(u.status, STATUS_OK);
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR(full.covariance(a, a) - u.covariance(a, a), b.variances.at<double>(g, a),
                        1e-9 * b.total.at<double>(a)) << b.groups[g] << " " << b.outputs[a];
    }
    // Each view's image noise: Sigma_p must stay positive definite, so its block is scaled by s = 1e-6; the
    // linearized variance is linear in it, so the drop is exactly (1 - s) times the group's term. The
    // triangulator's weights do not change.
    const double s = 1e-6;
    for (int view = 0; view < 2; ++view)
    {
        InputErrors e = errors;
        e.imagePointCov = errors.imagePointCov.clone();
        e.imagePointCov.rowRange(2 * view, 2 * view + 2) *= s;
        const PointUncertainty u = lin->propagatePoint(tri, p, e, X);
        ASSERT_EQ(u.status, STATUS_OK);
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR((full.covariance(a, a) - u.covariance(a, a)) / (1 - s), b.variances.at<double>(view, a),
                        1e-9 * b.total.at<double>(a)) << b.groups[view] << " " << b.outputs[a];
    }
    // The depth of a far point is dominated by the image noise and the pose of camera 2, not by distortion.
    EXPECT_GT(b.shares.at<double>(groupOf(b, "view1.image"), 2), b.shares.at<double>(groupOf(b, "view0.distortion"), 2));
}

TEST(StereoUncertainty_ErrorBudget, sensitivitiesAreDerivativesInMrcalUnits)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const Vec3d X(-60, 40, 1500);
    InputErrors errors;
    errors.imagePointCov = cv::Mat(1, 1, CV_64F, Scalar(0.25));
    errors.paramCov = su_test::rigCalibrationCov(*rig);
    const ErrorBudget b = computeErrorBudget(tri, Matx13d(X[0], X[1], X[2]), errors);
    ASSERT_EQ(b.status, STATUS_OK);
    const cv::Mat p = su_test::imagePointsInEveryView(*rig, cv::Mat(Matx13d(X[0], X[1], X[2]))).reshape(1, 4);
    ASSERT_FALSE(p.empty());
    cv::Mat k;
    rig->getParams(k);
    // The triangulated point differentiated numerically in each input, in the budget's units, with steps of
    // 1e-3 of the unit (px, mrad, mm, 1). T is solved to ~1e-12 relative, so the rounding part of a quotient
    // is ~1e-12 |x| / h, ~2e-6 mm per unit here, against a tolerance of 1e-5 of the largest (~4 mm/px).
    const int n2 = 4, np = k.rows;
    Vec3d x0;
    ASSERT_EQ(tri->triangulatePoint(p.ptr<double>(), x0), STATUS_OK);
    auto triangulate = [&](const cv::Mat& pp, const cv::Mat& kk, Vec3d& x) {
        return Triangulator::create(rig->withParams(kk))->triangulatePoint(pp.ptr<double>(), x, &x0) == STATUS_OK;
    };
    cv::Mat J(n2 + np, 3, CV_64F);
    for (int i = 0; i < n2 + np; ++i)
    {
        const std::string unit = b.inputUnits[i];
        const double h = 1e-3, scale = unit == "mrad" ? 1e-3 : 1.0;
        cv::Mat pp = p.clone(), pm = p.clone(), kp = k.clone(), km = k.clone();
        if (i < n2)
        {
            pp.at<double>(i) += h;
            pm.at<double>(i) -= h;
        }
        else
        {
            kp.at<double>(i - n2) += h * scale;
            km.at<double>(i - n2) -= h * scale;
        }
        Vec3d xp, xm;
        ASSERT_TRUE(triangulate(pp, kp, xp) && triangulate(pm, km, xm)) << b.inputs[i];
        for (int a = 0; a < 3; ++a)
            J.at<double>(i, a) = (xp[a] - xm[a]) / (2 * h);
    }
    EXPECT_TRUE(su_test::jacobianNear(b.sensitivities.t(), J.t(), 1e-5));
    // Units: px for the pixels and fx, mrad for a rotation, mm for a translation, 1 for k1.
    const auto unitOf = [&](const std::string& name) {
        for (size_t i = 0; i < b.inputs.size(); ++i)
            if (b.inputs[i] == name)
                return std::string(b.inputUnits[i]);
        return std::string("?");
    };
    EXPECT_EQ(unitOf("view1.u"), "px");
    EXPECT_EQ(unitOf("view0.fx"), "px");
    EXPECT_EQ(unitOf("view1.ry"), "mrad");
    EXPECT_EQ(unitOf("view1.tx"), "mm");
    EXPECT_EQ(unitOf("view0.k1"), "1");
    // The input sigmas in the same units: 0.5 px, 0.1 mrad for view1.ry.
    for (size_t i = 0; i < b.inputs.size(); ++i)
    {
        if (b.inputs[i] == "view0.u")
        {
            EXPECT_NEAR(b.inputSigmas.at<double>((int)i), 0.5, 1e-12);
        }
        if (b.inputs[i] == "view1.ry")
        {
            EXPECT_NEAR(b.inputSigmas.at<double>((int)i), 0.1, 1e-12);
        }
    }
}

TEST(StereoUncertainty_ErrorBudget, endoscopeMeasurementBudgetSumsToTheMeasurementVariance)
{
    const Ptr<ImageFormationModel> endo = builtinModel("paper-endoscope");
    const Ptr<Triangulator> tri = Triangulator::create(endo);
    const cv::Mat ends = (cv::Mat_<double>(2, 3) << -1, 0.5, 20, 1, 0.5, 21);
    InputErrors errors;
    errors.imagePointCov = cv::Mat(1, 1, CV_64F, Scalar(0.09));
    // Small errors on every prism parameter: 1e-4 on n_g, 0.1 mrad on the angles, 1 um on the offsets.
    const std::vector<cv::String> names = endo->paramNames();
    errors.paramCov = cv::Mat::zeros((int)names.size(), (int)names.size(), CV_64F);
    for (int i = 0; i < (int)names.size(); ++i)
    {
        const std::string n = names[i];
        double sd = 0;
        if (n == "n_g") sd = 1e-4;
        else if (n.find("angle") != std::string::npos) sd = 1e-4;
        else if (n.size() > 2 && n.compare(n.size() - 2, 2, ".d") == 0) sd = 1e-3;
        else if (n == "fx" || n == "fy") sd = 0.5;
        errors.paramCov.at<double>(i, i) = sd * sd;
    }
    const Ptr<Measurement> length = SegmentLength::create();
    const ErrorBudget b = computeErrorBudget(tri, ends, errors, length);
    ASSERT_EQ(b.status, STATUS_OK);
    ASSERT_EQ(b.outputs.size(), 1u);
    const std::vector<cv::String> expected = {"view0.image", "view1.image", "intrinsics", "distortion", "glass_index",
                                              "plane1.view0", "plane1.view1", "plane2.view0", "plane2.view1",
                                              "lens_from_world"};
    ASSERT_EQ(b.groups, expected);

    const cv::Mat P = su_test::imagePointsInEveryView(*endo, ends);
    ASSERT_FALSE(P.empty());
    const Ptr<MeasurementPropagator> mp = MeasurementPropagator::create(LinearizationPropagator::create());
    const MeasurementUncertainty full = mp->estimate(tri, length, P, errors, ends);
    ASSERT_EQ(full.status, STATUS_OK);
    expectSharesSumToTotal(b, cv::Mat(1, 1, CV_64F, Scalar(full.sigma * full.sigma)));
    for (int g = 2; g < (int)b.groups.size(); ++g)
    {
        InputErrors e = errors;
        e.paramCov = withoutGroup(b, errors.paramCov, g);
        const MeasurementUncertainty u = mp->estimate(tri, length, P, e, ends);
        ASSERT_EQ(u.status, STATUS_OK);
        EXPECT_NEAR(full.sigma * full.sigma - u.sigma * u.sigma, b.variances.at<double>(g),
                    1e-9 * b.total.at<double>(0)) << b.groups[g];
    }
    // The glass index and the front faces matter for a length at 20 mm.
    EXPECT_GT(b.shares.at<double>(groupOf(b, "glass_index")), 1e-3);
}

TEST(StereoUncertainty_ErrorBudget, withoutCalibrationErrorOnlyTheImageGroups)
{
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Ptr<Triangulator> tri = Triangulator::create(rig);
    const ErrorBudget b = computeErrorBudget(tri, Matx13d(0, 0, 1000), InputErrors());
    ASSERT_EQ(b.status, STATUS_OK);
    ASSERT_EQ(b.groups, std::vector<cv::String>({"view0.image", "view1.image"}));
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(b.shares.at<double>(0, a) + b.shares.at<double>(1, a), 1.0, 1e-12);
    // A point no view sees has its status; bad arguments name themselves.
    EXPECT_EQ(computeErrorBudget(tri, Matx13d(0, 0, -1000), InputErrors()).status, STATUS_BEHIND_VIEW);
    EXPECT_THROW(computeErrorBudget(Ptr<Triangulator>(), Matx13d(0, 0, 1000), InputErrors()), cv::Exception);
    try
    {
        computeErrorBudget(tri, Matx13d(0, 0, 1000), InputErrors(), SegmentLength::create());
        ADD_FAILURE() << "one point for a segment";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("worldPoints"), std::string::npos) << e.err;
    }
}

}  // namespace
}  // namespace opencv_test
