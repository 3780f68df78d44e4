// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// `point`: the predicted error of one triangulated point (section 2 of the paper, for points). The true
// point is projected into every view; each method then estimates the bias and covariance of x^.
#include <iostream>
#include <limits>

#include "budget_output.hpp"
#include "commands.hpp"
#include "errors_options.hpp"
#include "table_io.hpp"

namespace su_tool {

using namespace cv::stereo_uncertainty;

//! The stacked image points of a world point; throws UsageError when a view does not see it.
cv::Mat imagePointsOrFail(const ImageFormationModel& model, const cv::Vec3d& X, const std::string& what)
{
    cv::Mat p(1, 2 * model.numViews(), CV_64F);
    for (int i = 0; i < model.numViews(); ++i)
    {
        cv::Vec2d q;
        int st = model.projectPoint(i, X, q);
        if (st == STATUS_OK && !model.isInImage(i, cv::Point2d(q[0], q[1])))
            st = STATUS_OUTSIDE_IMAGE;
        if (st != STATUS_OK)
            throw UsageError(what + ": " + cv::format("(%g, %g, %g)", X[0], X[1], X[2]) + " is not seen by view " +
                             std::to_string(i + 1) + " (" + statusName(st) + ")");
        p.at<double>(2 * i) = q[0];
        p.at<double>(2 * i + 1) = q[1];
    }
    return p;
}

static std::vector<double> vec(const cv::Vec3d& v) { return {v[0], v[1], v[2]}; }

int cmdPoint(int argc, char** argv)
{
    std::vector<OptionSpec> specs = {
        {"calib", "C", "paper-rig", false, kCalibHelp},
        {"point", "X,Y,Z", "", true, "the true world point, in the calibration's length unit (mm for the built-in systems; world frame)"},
        {"method", "M", "all", false, "linear, unscented, montecarlo, a comma-separated list, or all"},
        {"output", "OUT", "", true, "results: .json, .yml or .xml (cv::FileStorage)"},
        {"samples-output", "FILE.csv", "", false,
         "also write the Monte Carlo estimates x,y,z and their squared Mahalanobis distances d2 (for histograms)"}};
    for (const OptionSpec& s : errorOptionSpecs())
        specs.push_back(s);
    specs.push_back(budgetOptionSpec());
    Options opts("point",
                 "Predicts the bias and covariance of a triangulated point: the true point is projected into every "
                 "view, then each method (linearization, unscented transform, Monte Carlo) estimates.",
                 specs);
    if (!opts.parse(argc, argv, 2))
        return 0;
    const std::string out = opts.str("output"), fmt = outputFormat(out, "point", true);
    const std::vector<std::string> methods = methodList(opts, {"linear", "unscented", "montecarlo", "all"});
    const double probability = probabilityOption(opts);
    const cv::Vec3d X = parsePoint(opts.str("point"), "--point");
    const Calibration calib = loadCalibration(opts.str("calib"));
    const cv::Mat p = imagePointsOrFail(*calib.model, X, "--point");
    const InputErrors errors = inputErrors(opts, calib);
    const cv::Ptr<Triangulator> tri = Triangulator::create(calib.model, errors.imagePointCov);

    std::vector<std::pair<std::string, PointUncertainty>> results;
    for (const std::string& m : methods)
    {
        const cv::Ptr<ErrorPropagator> prop = makePropagator(m, opts, opts.has("samples-output"));
        PointUncertainty u;
        withProgress(m, [&] { u = prop->propagatePoint(tri, p, errors, X); });
        if (u.status != STATUS_OK)
            throw UsageError(m + ": the estimate failed (" + statusName(u.status) + ")");
        results.emplace_back(m, u);
    }

    ErrorBudget budget;
    if (opts.has("budget"))
        budget = budgetOrFail(tri, cv::Mat(cv::Matx13d(X[0], X[1], X[2])), errors, cv::Ptr<Measurement>());

    cv::stereo_uncertainty::AtomicFileWriter file(out);
    {
        cv::FileStorage fs(file.temporaryName(), fileStorageFlags(fmt));
        if (!fs.isOpened())
            throw UsageError(out + ": cannot open the file for writing");
        fs << "point" << vec(X);
        const cv::Mat covP = errors.imagePointCov;
        if (covP.total() == 1)
            fs << "sigma_p" << std::sqrt(covP.at<double>(0));
        else
        {
            std::vector<double> sd;
            const cv::Mat full = covP.rows == covP.cols ? covP : cv::Mat();
            for (int i = 0; i < full.rows; ++i)
                sd.push_back(std::sqrt(full.at<double>(i, i)));
            for (int i = 0; full.empty() && i < covP.rows; ++i)
                sd.push_back(std::sqrt(covP.at<double>(i, i % 2)));
            fs << "sigma_p" << sd;
        }
        fs << "calibration_error" << (int)!errors.paramCov.empty();
        fs << "probability" << probability;
        fs << "methods" << "{";
        for (const auto& r : results)
        {
            const PointUncertainty& u = r.second;
            fs << r.first << "{";
            fs << "mean" << vec(u.mean) << "bias" << vec(u.bias);
            std::vector<double> cov(9);
            for (int a = 0; a < 9; ++a)
                cov[a] = u.covariance(a / 3, a % 3);
            fs << "cov" << cov << "sigma" << vec(u.sigma());
            if (u.method == METHOD_MONTE_CARLO)
            {
                const MonteCarloStatistics& mc = u.monteCarlo;
                fs << "samples" << mc.numSamples << "failed" << mc.numFailed;
                fs << "stderr_sigma" << std::vector<double>(mc.stderrSigma.begin<double>(), mc.stderrSigma.end<double>());
                fs << "z_interval" << std::vector<double>{mc.lower.at<double>(2), mc.upper.at<double>(2)};
                fs << "ks_statistic" << mc.ksStatistic << "ks_critical_1pct" << mc.ksCriticalValue;
            }
            fs << "}";
        }
        fs << "}";
        if (opts.has("budget"))
            writeBudget(fs, budget);
        fs.release();
    }
    if (opts.has("budget") && !opts.str("budget").empty())
        writeBudgetCsv(opts.str("budget"), budget);
    if (opts.has("samples-output"))
    {
        const std::string so = opts.str("samples-output");
        if (outputFormat(so) != "csv")
            throw UsageError("--samples-output: " + so + " must be a .csv file");
        const PointUncertainty* mc = 0;
        for (const auto& r : results)
            if (r.second.method == METHOD_MONTE_CARLO)
                mc = &r.second;
        if (!mc)
            throw UsageError("--samples-output: needs the montecarlo method");
        const cv::Mat& Y = mc->monteCarlo.samples;
        const cv::Mat& d2 = mc->monteCarlo.mahalanobis;
        std::vector<std::vector<double>> rows(Y.rows, std::vector<double>(4));
        for (int i = 0; i < Y.rows; ++i)
        {
            for (int a = 0; a < 3; ++a)
                rows[i][a] = Y.at<double>(i, a);
            rows[i][3] = d2.empty() ? std::numeric_limits<double>::quiet_NaN() : d2.at<double>(i);
        }
        writeTable(so, "samples", {"x", "y", "z", "d2"}, rows, std::vector<std::string>(Y.rows, "ok"));
    }
    file.commit();

    if (calib.unit.empty())
        std::cout << cv::format("point (%g, %g, %g) on %s (lengths in %s)\n", X[0], X[1], X[2],
                                opts.str("calib").c_str(), lengthUnit(calib).c_str());
    else
        std::cout << cv::format("point (%g, %g, %g) %s on %s\n", X[0], X[1], X[2], calib.unit.c_str(),
                                opts.str("calib").c_str());
    std::cout << cv::format("%-11s %10s %10s %10s   %9s %9s %9s\n", "method", "bias x", "bias y", "bias z", "sigma x",
                            "sigma y", "sigma z");
    for (const auto& r : results)
    {
        const cv::Vec3d b = r.second.bias, s = r.second.sigma();
        std::cout << cv::format("%-11s %10.4g %10.4g %10.4g   %9.4g %9.4g %9.4g\n", r.first.c_str(), b[0], b[1], b[2], s[0],
                                s[1], s[2]);
    }
    // Monte Carlo's figures are over the samples T could triangulate: say how many it could not (the JSON's
    // `failed`), since a share of them biases the figures towards the samples that remained.
    for (const auto& r : results)
        if (r.second.method == METHOD_MONTE_CARLO)
            std::cout << cv::format("montecarlo: %d samples, %d failed\n", r.second.monteCarlo.numSamples,
                                    r.second.monteCarlo.numFailed);
    if (opts.has("budget"))
        printBudget(std::cout, budget);
    return 0;
}

}  // namespace su_tool
