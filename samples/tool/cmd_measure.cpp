// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// `measure`: the predicted error of a geometric measurement r of M points (section 2 of the paper, for
// measurements; section 3, "segment length"). The true points are projected into every view; each method then
// estimates r's bias, standard deviation and confidence interval.
#include <cmath>
#include <iostream>

#include "budget_output.hpp"
#include "commands.hpp"
#include "errors_options.hpp"
#include "table_io.hpp"

namespace su_tool {

using namespace cv::stereo_uncertainty;

namespace {

const char* const kKinds = "length|area|point-line|point-plane|angle|polyline";

std::vector<cv::Vec3d> parsePoints(const std::string& text)
{
    std::vector<cv::Vec3d> points;
    const std::vector<std::string> parts = split(text, ';');
    for (size_t j = 0; j < parts.size(); ++j)
        points.push_back(parsePoint(parts[j], "--points (point " + std::to_string(j + 1) + ")"));
    return points;
}

//! The measurement of --kind for these points; throws UsageError for a wrong count or degenerate points.
cv::Ptr<Measurement> measurementFor(const std::string& kind, const std::vector<cv::Vec3d>& X)
{
    const std::string kinds = kKinds;
    if (("|" + kinds + "|").find("|" + kind + "|") == std::string::npos)
        throw UsageError("--kind: '" + kind + "' is not one of " + kinds);
    const int M = (int)X.size();
    if (kind == "angle" && M != 3 && M != 4)
        throw UsageError("--points: kind 'angle' takes 3 points (an angle at the middle one) or 4 (two segments), got " +
                         std::to_string(M));
    const cv::Ptr<Measurement> m = createMeasurement(kind, kind == "angle" ? M : 0);
    if (!m->acceptsNumPoints(M))
        throw UsageError("--points: kind '" + kind + "' takes " + std::to_string(m->numPoints()) +
                         (m->acceptsNumPoints(m->numPoints() + 1) ? " or more" : "") + " points, got " + std::to_string(M));
    std::vector<double> flat;
    for (const cv::Vec3d& x : X)
        flat.insert(flat.end(), {x[0], x[1], x[2]});
    const std::string why = m->degeneracy(flat.data(), M);
    if (!why.empty())
        throw UsageError("--points: " + why);
    return m;
}

struct MethodRun
{
    std::string name;
    MeasurementUncertainty u;
};

std::vector<double> pair(double a, double b) { return {a, b}; }

//! A method whose moments come from samples (Monte Carlo, point sampling): it has the sample-based extras.
bool sampled(const MeasurementUncertainty& u) { return u.analysis == ANALYSIS_MOMENTS && u.numSamples > 0; }

/** The status written for a method: STATUS_OK only when every number written for it is finite. The library
already reports a non-finite result as MEASUREMENT_NOT_FINITE; this keeps NaN out of the file regardless
(cv::FileStorage writes ".Nan", which is not JSON). */
int writtenStatus(const MeasurementUncertainty& u)
{
    if (u.status != STATUS_OK)
        return u.status;
    std::vector<double> v = {u.interval.lower, u.interval.upper};
    if (u.analysis == ANALYSIS_MOMENTS)
        v.insert(v.end(), {u.mean, u.bias, u.sigma});
    else
        v.push_back(u.regionQuantile);
    if (sampled(u))
    {
        v.push_back(u.pointSkewness);
        v.insert(v.end(), {u.shortestInterval.lower, u.shortestInterval.upper, u.stderrLower, u.stderrUpper,
                           u.stderrShortestLower, u.stderrShortestUpper, u.stderrMean, u.stderrSigma, u.skewness,
                           u.stderrSkewness});
        v.insert(v.end(), u.histogramEdges.begin<double>(), u.histogramEdges.end<double>());
    }
    for (double x : v)
        if (!std::isfinite(x))
            return MEASUREMENT_NOT_FINITE;
    return STATUS_OK;
}

}  // namespace

int cmdMeasure(int argc, char** argv)
{
    std::vector<OptionSpec> specs = {
        {"calib", "C", "paper-rig", false, kCalibHelp},
        {"kind", "K", "", true, std::string("the measurement: ") + kKinds},
        {"points", "\"x1,y1,z1;x2,y2,z2;...\"", "", true,
         "the true world points, in the calibration's length unit (world frame), in the kind's order: length 2 points; area 3; point-line: the "
         "point, then 2 points of the line; point-plane: the point, then 3 points of the plane; angle: 3 (at the "
         "middle point) or 4 (between segments 1-2 and 3-4); polyline 2 or more. Values may start with '-' "
         "(--points -0.5,0,10;0.5,0,10 or --points=-0.5,0,10;0.5,0,10)"},
        {"method", "M", "all",
         false, "linear, unscented, montecarlo, point-sampling (the UT's joint Gaussian of the points sampled through "
                "the measurement: skewed measurements at a small fraction of Monte Carlo's cost), interval-linear, "
                "interval-unscented, ellipsoid (range over the chi2 ellipsoid of the UT's points), a comma-separated "
                "list, or all"},
        {"output", "OUT", "", true, "results: .json, .yml or .xml (cv::FileStorage)"}};
    for (const OptionSpec& s : errorOptionSpecs())
        specs.push_back(s);
    specs.push_back(budgetOptionSpec());
    Options opts("measure",
                 "Predicts the bias, standard deviation and confidence interval of a measurement (a length, an "
                 "area, a distance, an angle) made from triangulated points: the true points are projected into "
                 "every view, then each method estimates (Gorevoy et al. 2018, section 2: linearization, the "
                 "unscented transform, Monte Carlo, and their interval analysis).",
                 specs);
    if (!opts.parse(argc, argv, 2))
        return 0;
    const std::string out = opts.str("output"), fmt = outputFormat(out, "measure", true);
    const std::vector<std::string> methods = methodList(
        opts, {"linear", "unscented", "montecarlo", "point-sampling", "interval-linear", "interval-unscented", "ellipsoid", "all"});
    const double probability = probabilityOption(opts);
    const std::string kind = opts.str("kind");
    const std::vector<cv::Vec3d> X = parsePoints(opts.str("points"));
    const cv::Ptr<Measurement> measurement = measurementFor(kind, X);
    const Calibration calib = loadCalibration(opts.str("calib"));
    cv::Mat P;
    for (size_t j = 0; j < X.size(); ++j)
        P.push_back(imagePointsOrFail(*calib.model, X[j], "--points (point " + std::to_string(j + 1) + ")"));
    const cv::Mat truePoints = cv::Mat((int)X.size(), 3, CV_64F, (void*)X.data()).clone();
    const InputErrors errors = inputErrors(opts, calib);
    const cv::Ptr<Triangulator> tri = Triangulator::create(calib.model, errors.imagePointCov);

    std::vector<MethodRun> results;
    for (const std::string& m : methods)
    {
        const cv::Ptr<MeasurementPropagator> prop = makeMeasurementPropagator(m, opts, probability);
        MethodRun r;
        r.name = m;
        withProgress(m, [&] { r.u = prop->estimate(tri, measurement, P, errors, truePoints); });
        results.push_back(r);
    }

    ErrorBudget budget;
    if (opts.has("budget"))
        budget = budgetOrFail(tri, truePoints, errors, measurement);

    cv::stereo_uncertainty::AtomicFileWriter file(out);
    {
        cv::FileStorage fs(file.temporaryName(), fileStorageFlags(fmt));
        if (!fs.isOpened())
            throw UsageError(out + ": cannot open the file for writing");
        fs << "kind" << kind << "unit" << measurementUnit(*measurement, calib, true);
        fs << "points" << "[";
        for (const cv::Vec3d& x : X)
            fs << std::vector<double>{x[0], x[1], x[2]};
        fs << "]";
        if (errors.imagePointCov.total() == 1)
            fs << "sigma_p" << std::sqrt(errors.imagePointCov.at<double>(0));
        fs << "calibration_error" << (int)!errors.paramCov.empty();
        fs << "probability" << probability;
        fs << "true_value" << results.front().u.trueValue;
        fs << "methods" << "{";
        for (const MethodRun& r : results)
        {
            const MeasurementUncertainty& u = r.u;
            fs << r.name << "{";
            const int status = writtenStatus(u);
            fs << "status" << measurementStatusName(status);
            if (status == STATUS_OK)
            {
                if (u.analysis == ANALYSIS_MOMENTS)
                    fs << "mean" << u.mean << "bias" << u.bias << "sigma" << u.sigma;
                fs << "interval" << pair(u.interval.lower, u.interval.upper);
                if (u.analysis != ANALYSIS_MOMENTS)
                    fs << "region_quantile" << u.regionQuantile << "region_dof" << u.regionDof;
                if (sampled(u))
                {
                    fs << "shortest_interval" << pair(u.shortestInterval.lower, u.shortestInterval.upper);
                    fs << "stderr_interval" << pair(u.stderrLower, u.stderrUpper);
                    fs << "stderr_shortest_interval" << pair(u.stderrShortestLower, u.stderrShortestUpper);
                    fs << "stderr_mean" << u.stderrMean << "stderr_sigma" << u.stderrSigma;
                    fs << "skewness" << u.skewness << "stderr_skewness" << u.stderrSkewness;
                    fs << "histogram" << "{";
                    fs << "edges" << std::vector<double>(u.histogramEdges.begin<double>(), u.histogramEdges.end<double>());
                    fs << "counts" << std::vector<int>(u.histogramCounts.begin<int>(), u.histogramCounts.end<int>());
                    fs << "}";
                    if (u.method == METHOD_POINT_SAMPLING)
                        fs << "point_skewness" << u.pointSkewness << "non_gaussian_points" << (int)u.nonGaussianPoints;
                }
            }
            if (u.numSamples > 0)
                fs << "samples" << u.numSamples << "failed" << u.numFailed;
            fs << "}";
        }
        fs << "}";
        if (opts.has("budget"))
            writeBudget(fs, budget);
        fs.release();
    }
    if (opts.has("budget") && !opts.str("budget").empty())
        writeBudgetCsv(opts.str("budget"), budget);
    file.commit();

    std::cout << cv::format("%s of %d points on %s: true value %.6g %s, P = %g\n", kind.c_str(), (int)X.size(),
                            opts.str("calib").c_str(), results.front().u.trueValue, measurementUnit(*measurement, calib, false).c_str(), probability);
    std::cout << cv::format("%-19s %12s %12s %12s   %12s %12s\n", "method", "mean", "bias", "sigma", "lower", "upper");
    for (const MethodRun& r : results)
    {
        const MeasurementUncertainty& u = r.u;
        const int status = writtenStatus(u);
        if (status != STATUS_OK)
            std::cout << cv::format("%-19s %s\n", r.name.c_str(), measurementStatusName(status).c_str());
        else if (u.analysis == ANALYSIS_MOMENTS)
            std::cout << cv::format("%-19s %12.6g %12.6g %12.6g   %12.6g %12.6g\n", r.name.c_str(), u.mean, u.bias, u.sigma,
                                    u.interval.lower, u.interval.upper);
        else
            std::cout << cv::format("%-19s %12s %12s %12s   %12.6g %12.6g\n", r.name.c_str(), "", "", "", u.interval.lower,
                                    u.interval.upper);
    }
    for (const MethodRun& r : results)
        if (writtenStatus(r.u) == STATUS_OK && r.u.nonGaussianPoints)
            warnNonGaussianPoints("measure", r.name, r.u.pointSkewness, opts.number("max-point-skewness"));
    if (opts.has("budget"))
        printBudget(std::cout, budget);
    return 0;
}

}  // namespace su_tool
