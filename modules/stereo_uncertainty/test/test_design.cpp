// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Design mode: the parametric systems reproduce the built-in models, the criterion is the statistic of the
// propagators' per-point results, the optimizer reaches the best of an exhaustive grid with a tenth of its
// evaluations, its optimum agrees with Monte Carlo, and bad designs say why.
#include "test_precomp.hpp"

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;

//! The rig study of the issue: sigma_z <= 2 mm at 1-3 m; baseline and toe-in varied.
DesignProblem rigProblem()
{
    DesignProblem p;
    p.start = RigDesign::create();
    p.variables = {"baseline", "toe_in"};
    p.lower = {100, 0.0};
    p.upper = {600, 0.5};
    p.volumePoints = workingVolumeGrid(Vec3d(-80, -80, 1000), Vec3d(80, 80, 3000), Vec3i(2, 2, 3));
    p.errors.imagePointCov = cv::Mat(1, 1, CV_64F, Scalar(0.25));  // sigma_p = 0.5 px
    return p;
}

//! The endoscope study: prism angle and glass index varied, total internal reflection as the constraint.
DesignProblem endoscopeProblem()
{
    DesignProblem p;
    p.start = EndoscopeDesign::create();
    p.variables = {"prism_angle", "glass_index"};
    p.lower = {0.45, 1.45};
    p.upper = {0.85, 1.95};
    p.volumePoints = workingVolumeGrid(Vec3d(-2, -2, 15), Vec3d(2, 2, 30), Vec3i(2, 2, 2));
    p.errors.imagePointCov = cv::Mat(1, 1, CV_64F, Scalar(0.09));  // sigma_p = 0.3 px
    return p;
}

TEST(StereoUncertainty_Design, defaultDesignsAreTheBuiltinModels)
{
    const Ptr<ImageFormationModel> rig = RigDesign::create()->createModel();
    const Ptr<ImageFormationModel> paperRig = builtinModel("paper-rig");
    ASSERT_EQ(rig->paramNames(), paperRig->paramNames());
    cv::Mat k, kPaper;
    rig->getParams(k);
    paperRig->getParams(kPaper);
    EXPECT_LE(cv::norm(k, kPaper, NORM_INF), 1e-12 * cv::norm(kPaper, NORM_INF));

    // The canonical endoscope of the specification (prism-model.md): the design's defaults, and the same
    // geometry when given its parameters explicitly.
    EndoscopeDesign::Params ep;
    ep.prismAngle = 38 * CV_PI / 180;
    ep.glassIndex = 1.5168;
    ep.plane1Z = 0.8;
    ep.ridgeZ = 2.3;
    ep.focalLength = 910 * 0.0014;
    ep.pixelPitch = 0.0014;
    ep.imageSize = Size(1920, 1080);
    ep.k1 = 0.05;
    ep.k2 = 0;
    const Ptr<ImageFormationModel> endo = EndoscopeDesign::create(ep)->createModel();
    const Ptr<ImageFormationModel> canonical = builtinModel("paper-endoscope");
    ASSERT_EQ(endo->paramNames(), canonical->paramNames());
    endo->getParams(k);
    canonical->getParams(kPaper);
    EXPECT_LE(cv::norm(k, kPaper, NORM_INF), 1e-12 * cv::norm(kPaper, NORM_INF));
    // Plane 2 of view 0 passes through the ridge (0, 0, 2.3) with n = normalize(-tan 38 deg, 0, 1).
    const PrismModel& prism = dynamic_cast<const PrismModel&>(*endo);
    const PrismModel::Geometry g = prism.getGeometry();
    const double t = std::tan(38 * CV_PI / 180);
    EXPECT_NEAR(cv::norm(g.view0Plane2Normal - Vec3d(-t, 0, 1) / std::sqrt(1 + t * t)), 0, 1e-14);
    EXPECT_NEAR(g.view0Plane2Normal.dot(Vec3d(0, 0, 2.3)), g.view0Plane2Offset, 1e-14);
    EXPECT_NEAR(g.view1Plane2Normal.dot(Vec3d(0, 0, 2.3)), g.view1Plane2Offset, 1e-14);
    EXPECT_EQ(g.uSplit, 960);
    // The spec's sanity figure: (0, 0, 25) images at u ~ 623.94 (channel 1) and ~ 1296.06 (channel 2).
    Vec2d q0, q1;
    ASSERT_EQ(endo->projectPoint(0, Vec3d(0, 0, 25), q0), STATUS_OK);
    ASSERT_EQ(endo->projectPoint(1, Vec3d(0, 0, 25), q1), STATUS_OK);
    EXPECT_NEAR(q0[0], 623.94, 0.01);
    EXPECT_NEAR(q1[0], 1296.06, 0.01);
    EXPECT_NEAR(q0[1], 540, 1e-9);
}

TEST(StereoUncertainty_Design, variablesAreCheckedAndNamed)
{
    const Ptr<SystemDesign> rig = RigDesign::create();
    EXPECT_EQ(rig->variableIndex("toe_in"), 1);
    EXPECT_EQ(rig->variableUnits()[1], "rad");
    EXPECT_FALSE(rig->isContinuous(rig->variableIndex("image_width")));
    cv::Mat v;
    rig->getVariables(v);
    ASSERT_EQ(v.rows, (int)rig->variableNames().size());
    v.at<double>(0) = 350;
    EXPECT_EQ(rig->withVariables(v).dynamicCast<RigDesign>()->getParams().baseline, 350);
    v.at<double>(0) = -1;
    try
    {
        rig->withVariables(v);
        ADD_FAILURE() << "negative baseline";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("baseline must be positive"), std::string::npos) << e.err;
    }
    try
    {
        rig->variableIndex("base_line");
        ADD_FAILURE() << "unknown variable";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("baseline, toe_in"), std::string::npos) << e.err;
    }
    EndoscopeDesign::Params ep;
    ep.glassIndex = 0.9;
    EXPECT_THROW(EndoscopeDesign::create(ep), cv::Exception);
}

TEST(StereoUncertainty_Design, criterionIsTheStatisticOfThePropagatorsPointResults)
{
    const DesignProblem p = rigProblem();
    DesignCriterion c;
    const DesignEvaluation e = evaluateDesign(p.start, p.volumePoints, c, p.errors);
    ASSERT_EQ(e.violations, DESIGN_FEASIBLE) << e.reason;
    const Ptr<ImageFormationModel> model = p.start->createModel();
    const Ptr<Triangulator> tri = Triangulator::create(model, p.errors.imagePointCov);
    const Ptr<ErrorPropagator> lin = LinearizationPropagator::create();
    std::vector<double> sz;
    for (int j = 0; j < p.volumePoints.rows; ++j)
    {
        const Vec3d X(p.volumePoints.ptr<double>(j));
        const cv::Mat q = su_test::imagePointsInEveryView(*model, p.volumePoints.row(j));
        ASSERT_FALSE(q.empty());
        const PointUncertainty u = lin->propagatePoint(tri, q, p.errors, X);
        ASSERT_EQ(u.status, STATUS_OK);
        sz.push_back(std::sqrt(u.covariance(2, 2)));
        EXPECT_NEAR(e.pointValues.at<double>(j), sz.back(), 1e-12 * sz.back());
    }
    EXPECT_EQ(e.value, *std::max_element(sz.begin(), sz.end()));
    // The far corners dominate: sigma_z grows with z^2.
    EXPECT_GE(p.volumePoints.at<double>(e.criticalPoints[0], 2), 3000);

    // The 95th percentile, interpolated as numpy.percentile.
    c.statistic = DESIGN_PERCENTILE_95;
    const DesignEvaluation e95 = evaluateDesign(p.start, p.volumePoints, c, p.errors);
    std::vector<double> sorted = sz;
    std::sort(sorted.begin(), sorted.end());
    const double h = 0.95 * (sorted.size() - 1);
    const size_t lo = (size_t)h;
    const double expected = sorted[lo] + (h - lo) * (sorted[std::min(lo + 1, sorted.size() - 1)] - sorted[lo]);
    EXPECT_NEAR(e95.value, expected, 1e-12 * expected);

    // Independent of the thread count.
    const int threads = getNumThreads();
    setNumThreads(1);
    const DesignEvaluation e1 = evaluateDesign(p.start, p.volumePoints, DesignCriterion(), p.errors);
    setNumThreads(threads);
    EXPECT_EQ(cv::norm(e1.pointValues, e.pointValues, NORM_INF), 0);
}

TEST(StereoUncertainty_Design, segmentCriterionIsTheMeasurementInterval)
{
    const DesignProblem p = endoscopeProblem();
    DesignCriterion c;
    c.quantity = DESIGN_SEGMENT_INTERVAL;
    c.segmentLength = 1;
    c.segmentDirection = Vec3d(0, 0, 2);  // normalized by the criterion
    const cv::Mat volume = (cv::Mat_<double>(1, 3) << 0.5, 0, 20);
    const DesignEvaluation e = evaluateDesign(p.start, volume, c, p.errors);
    ASSERT_EQ(e.violations, DESIGN_FEASIBLE) << e.reason;
    const Ptr<ImageFormationModel> model = p.start->createModel();
    const cv::Mat ends = (cv::Mat_<double>(2, 3) << 0.5, 0, 19.5, 0.5, 0, 20.5);
    const cv::Mat P = su_test::imagePointsInEveryView(*model, ends);
    ASSERT_FALSE(P.empty());
    const MeasurementUncertainty u = MeasurementPropagator::create(LinearizationPropagator::create())
        ->estimate(Triangulator::create(model, p.errors.imagePointCov), SegmentLength::create(), P, p.errors, ends);
    ASSERT_EQ(u.status, STATUS_OK);
    EXPECT_NEAR(e.value, 0.5 * (u.interval.upper - u.interval.lower), 1e-12);
}

//! The Done-when check: the optimizer within 1% of the grid's best with at most a tenth of its evaluations,
//! and the Monte Carlo check of its optimum agrees with the prediction within 2% + 4 standard errors.
DesignResult expectOptimizerBeatsGrid(const DesignProblem& p, const char* what)
{
    const Ptr<DesignOptimizer> opt = DesignOptimizer::create();
    const DesignResult grid = opt->gridSearch(p, {50, 50});
    EXPECT_TRUE(grid.feasible) << grid.message;
    const DesignResult r = opt->optimize(p);
    EXPECT_TRUE(r.feasible) << r.message;
    if (!grid.feasible || !r.feasible || r.sensitivities.size() != 2)
    {
        ADD_FAILURE() << what << ": no feasible optimum";
        return r;
    }
    std::cout << what << ": start " << r.before.value << ", optimum " << r.after.value << " at (" << r.values[0] << ", "
              << r.values[1] << ") in " << r.numEvaluations << " evaluations; grid best " << grid.after.value << " at ("
              << grid.values[0] << ", " << grid.values[1] << ") in " << grid.numEvaluations << "; active:";
    for (const cv::String& a : r.activeConstraints)
        std::cout << " " << a;
    std::cout << "; sensitivities " << r.sensitivities[0] << ", " << r.sensitivities[1] << std::endl;
    EXPECT_LE(r.after.value, 1.01 * grid.after.value) << what;
    EXPECT_LT(r.after.value, r.before.value) << what;
    EXPECT_LE(r.numEvaluations * 10, grid.numEvaluations) << what;
    // The optimum is re-evaluated to the same value.
    const DesignEvaluation again = evaluateDesign(r.design, p.volumePoints, p.criterion, p.errors);
    EXPECT_EQ(again.value, r.after.value);

    MonteCarloPropagator::Params mp;
    mp.numSamples = 20000;
    mp.seed = 7;
    const DesignMonteCarloCheck mc = checkDesignByMonteCarlo(r.design, p.volumePoints, p.criterion, p.errors, mp);
    EXPECT_EQ(mc.status, STATUS_OK);
    EXPECT_EQ(mc.predicted, r.after.value);
    EXPECT_GT(mc.stderrMonteCarlo, 0);
    // sigma's relative standard error is about 1/sqrt(2 n) = 0.5%.
    EXPECT_LT(mc.stderrMonteCarlo, 0.01 * mc.predicted);
    EXPECT_NEAR(mc.monteCarlo, mc.predicted, 0.02 * mc.predicted + 4 * mc.stderrMonteCarlo) << what;
    EXPECT_TRUE(mc.agrees);
    return r;
}

TEST(StereoUncertainty_DesignOptimizer, rigBaselineAndToeInWithinOnePercentOfTheGrid)
{
    expectOptimizerBeatsGrid(rigProblem(), "rig");
}

TEST(StereoUncertainty_DesignOptimizer, endoscopePrismAngleAndIndexWithTotalInternalReflection)
{
    const DesignProblem p = endoscopeProblem();
    const DesignResult r = expectOptimizerBeatsGrid(p, "endoscope");
    // The box holds designs that reflect totally (a steep face in dense glass: the central ray of a channel is
    // reflected) and designs whose common field misses the near corners of the volume; the optimum lies on the
    // boundary of the feasible region, where a larger angle or index stops seeing the volume.
    EndoscopeDesign::Params ep;
    ep.prismAngle = 0.85;
    ep.glassIndex = 1.95;
    const DesignEvaluation tir = evaluateDesign(EndoscopeDesign::create(ep), p.volumePoints, p.criterion, p.errors);
    EXPECT_EQ(tir.violations, DESIGN_TOTAL_INTERNAL_REFLECTION);
    EXPECT_NE(tir.reason.find("totally internally reflected"), std::string::npos) << tir.reason;
    ASSERT_TRUE(r.feasible);
    EXPECT_FALSE(r.activeConstraints.empty());
    // Both sensitivities negative: more angle and more index would lower sigma_z, were the volume still seen.
    EXPECT_LT(r.sensitivities[0], 0);
    EXPECT_LT(r.sensitivities[1], 0);
}

TEST(StereoUncertainty_DesignOptimizer, badDesignsSayWhy)
{
    // A working volume behind the rig.
    DesignProblem p = rigProblem();
    p.volumePoints = workingVolumeGrid(Vec3d(-100, -100, -3000), Vec3d(100, 100, -1000), Vec3i(2, 2, 2));
    DesignEvaluation e = evaluateDesign(p.start, p.volumePoints, DesignCriterion(), p.errors);
    EXPECT_TRUE(e.violations & DESIGN_NOT_VISIBLE);
    EXPECT_NE(e.reason.find("not seen by every view"), std::string::npos) << e.reason;
    DesignResult r = DesignOptimizer::create()->optimize(p);
    EXPECT_FALSE(r.feasible);
    EXPECT_NE(r.message.find("not_visible"), std::string::npos) << r.message;
    EXPECT_EQ(r.message.find('\n'), std::string::npos) << r.message;

    // Total internal reflection over the whole box.
    p = endoscopeProblem();
    p.lower = {1.0, 1.8};
    p.upper = {1.3, 1.95};
    r = DesignOptimizer::create()->optimize(p);
    EXPECT_FALSE(r.feasible);
    EXPECT_NE(r.message.find("total_internal_reflection"), std::string::npos) << r.message;

    // Inverted bounds name the variable.
    p = rigProblem();
    p.lower = {600, 0};
    p.upper = {100, 0.5};
    try
    {
        DesignOptimizer::create()->optimize(p);
        ADD_FAILURE() << "inverted bounds";
    }
    catch (const cv::Exception& ex)
    {
        EXPECT_NE(ex.err.find("'baseline'"), std::string::npos) << ex.err;
        EXPECT_NE(ex.err.find("inverted"), std::string::npos) << ex.err;
    }
    p = rigProblem();
    p.variables = {"baseline", "image_width"};
    EXPECT_THROW(DesignOptimizer::create()->optimize(p), cv::Exception);
    // A rig wider than its limit.
    RigDesign::Params rp;
    rp.maxWidth = 150;
    e = evaluateDesign(RigDesign::create(rp), rigProblem().volumePoints, DesignCriterion(), p.errors);
    EXPECT_EQ(e.violations, DESIGN_ENVELOPE);
    EXPECT_NE(e.reason.find("rig_width"), std::string::npos) << e.reason;
}

}  // namespace
}  // namespace opencv_test
