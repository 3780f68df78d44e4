// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// `sweep`: the chosen methods over a grid of the working volume, one output row per grid cell. The design
// study of the paper's Fig. 5-6 (points) at any resolution, on any calibration.
#include <cmath>
#include <iostream>
#include <limits>
#include <unistd.h>

#include "commands.hpp"
#include "errors_options.hpp"
#include "table_io.hpp"
#include "working_volume.hpp"

namespace su_tool {

using namespace cv::stereo_uncertainty;

namespace {

struct PointCell
{
    cv::Vec3d X;
    double sigmaP;
};

//! Column names of one method's results for points.
std::vector<std::string> pointColumns(const std::string& m)
{
    std::vector<std::string> c;
    for (const char* f : {"bias_x", "bias_y", "bias_z", "sigma_x", "sigma_y", "sigma_z", "cxx", "cxy", "cxz", "cyy",
                          "cyz", "czz"})
        c.push_back(m + "_" + f);
    if (m == "montecarlo")
        for (const char* f : {"stderr_sigma_x", "stderr_sigma_y", "stderr_sigma_z", "lower_x", "lower_y", "lower_z",
                              "upper_x", "upper_y", "upper_z", "ks", "failed"})
            c.push_back(m + "_" + f);
    return c;
}

void appendPointResult(const PointUncertainty& u, bool mc, std::vector<double>& row)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const bool ok = u.status == STATUS_OK;
    const cv::Vec3d s = u.sigma();
    for (int a = 0; a < 3; ++a)
        row.push_back(ok ? u.bias[a] : nan);
    for (int a = 0; a < 3; ++a)
        row.push_back(ok ? s[a] : nan);
    for (int k : {0, 1, 2, 4, 5, 8})
        row.push_back(ok ? u.covariance.val[k] : nan);
    if (!mc)
        return;
    const MonteCarloStatistics& st = u.monteCarlo;
    for (const cv::Mat* m : {&st.stderrSigma, &st.lower, &st.upper})
        for (int a = 0; a < 3; ++a)
            row.push_back(ok ? m->at<double>(a) : nan);
    row.push_back(ok ? st.ksStatistic : nan);
    row.push_back(st.numFailed);
}

//! Column names of one method's results for a measurement.
std::vector<std::string> segmentColumns(const std::string& method)
{
    std::string m = method;
    for (char& ch : m)
        if (ch == '-')
            ch = '_';
    std::vector<std::string> c;
    for (const char* f : {"mean", "bias", "sigma", "lower", "upper"})
        c.push_back(m + "_" + f);
    if (m == "montecarlo" || m == "point_sampling")
        for (const char* f : {"shortest_lower", "shortest_upper", "stderr_mean", "stderr_sigma", "stderr_lower",
                              "stderr_upper", "skewness", "stderr_skewness", "failed"})
            c.push_back(m + "_" + f);
    if (m == "point_sampling")
        for (const char* f : {"point_skewness", "non_gaussian_points"})
            c.push_back(m + "_" + f);
    return c;
}

void appendSegmentResult(const MeasurementUncertainty& u, bool mc, bool pointSampling, std::vector<double>& row)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const bool ok = u.status == STATUS_OK;
    const bool moments = u.analysis == ANALYSIS_MOMENTS;
    for (double v : {u.mean, u.bias, u.sigma})
        row.push_back(ok && moments ? v : nan);
    row.push_back(ok ? u.interval.lower : nan);
    row.push_back(ok ? u.interval.upper : nan);
    if (!mc)
        return;
    for (double v : {u.shortestInterval.lower, u.shortestInterval.upper, u.stderrMean, u.stderrSigma, u.stderrLower,
                     u.stderrUpper, u.skewness, u.stderrSkewness})
        row.push_back(ok ? v : nan);
    row.push_back(u.numFailed);
    if (!pointSampling)
        return;
    row.push_back(ok ? u.pointSkewness : nan);
    row.push_back(ok ? (double)u.nonGaussianPoints : nan);
}

//! The segment grid: one row per (z, x, y, length, orientation, sigma_p), the segment centred at (x, y, z).
int sweepSegments(const Options& opts, const Calibration& calib, const std::vector<std::string>& methods,
                  const std::vector<double>& zs, const std::vector<double>& xs, const std::vector<double>& ys,
                  const std::vector<double>& sigmas, const std::string& out)
{
    if (opts.str("kind") != "length")
        throw UsageError("--kind: the segment grid measures 'length' (got '" + opts.str("kind") + "')");
    const std::vector<double> lengths = parseRangeOrList(opts.str("length"), "--length");
    std::vector<cv::Vec3d> dirs;
    for (const std::string& o : split(opts.str("orientation"), ','))
    {
        if (o == "x") dirs.push_back(cv::Vec3d(1, 0, 0));
        else if (o == "y") dirs.push_back(cv::Vec3d(0, 1, 0));
        else if (o == "z") dirs.push_back(cv::Vec3d(0, 0, 1));
        else throw UsageError("--orientation: '" + o + "' is not one of x, y, z");
    }
    for (double l : lengths)
        if (!(l > 0))
            throw UsageError("--length: every value must be positive");
    const double probability = probabilityOption(opts);
    for (const std::string& m : methods)
        makeMeasurementPropagator(m, opts, probability);  // reject bad parameters before the sweep starts
    const cv::Ptr<Measurement> length = SegmentLength::create();

    std::vector<std::string> columns = {"x", "y", "z", "sigma_p", "length", "ux", "uy", "uz"};
    for (const std::string& m : methods)
        for (const std::string& c : segmentColumns(m))
            columns.push_back(c);
    std::vector<std::vector<double>> rows;
    std::vector<std::string> status;
    const bool tty = isatty(2);
    const size_t total = zs.size() * xs.size() * ys.size() * lengths.size() * dirs.size() * std::max<size_t>(1, sigmas.size());
    size_t cell = 0;
    int nonGaussian = 0;
    double worstPointSkewness = 0;
    for (double z : zs)
        for (double y : ys)
            for (double x : xs)
                for (double l : lengths)
                    for (const cv::Vec3d& u : dirs)
                        for (size_t si = 0; si < std::max<size_t>(1, sigmas.size()); ++si, ++cell)
                        {
                            if (tty)
                                std::cerr << "\rsweep: cell " << cell + 1 << "/" << total << std::flush;
                            const double sigmaP = sigmas.empty() ? 0.0 : sigmas[si];
                            const InputErrors errors = inputErrors(opts, calib, sigmaP);
                            const cv::Vec3d c(x, y, z), a = c - 0.5 * l * u, b = c + 0.5 * l * u;
                            std::vector<double> row = {x, y, z, std::sqrt(errors.imagePointCov.at<double>(0, 0)), l,
                                                       u[0], u[1], u[2]};
                            int st = STATUS_OK;
                            cv::Mat P(2, 2 * calib.model->numViews(), CV_64F);
                            for (int j = 0; j < 2 && st == STATUS_OK; ++j)
                                for (int v = 0; v < calib.model->numViews() && st == STATUS_OK; ++v)
                                {
                                    cv::Vec2d q;
                                    st = calib.model->projectPoint(v, j == 0 ? a : b, q);
                                    if (st == STATUS_OK && !calib.model->isInImage(v, cv::Point2d(q[0], q[1])))
                                        st = STATUS_OUTSIDE_IMAGE;
                                    P.at<double>(j, 2 * v) = q[0];
                                    P.at<double>(j, 2 * v + 1) = q[1];
                                }
                            const cv::Mat truePoints = (cv::Mat_<double>(2, 3) << a[0], a[1], a[2], b[0], b[1], b[2]);
                            const cv::Ptr<Triangulator> tri = Triangulator::create(calib.model, errors.imagePointCov);
                            for (const std::string& m : methods)
                            {
                                MeasurementUncertainty r;
                                r.status = st;
                                r.analysis = ANALYSIS_MOMENTS;
                                if (st == STATUS_OK)
                                    r = makeMeasurementPropagator(m, opts, probability)
                                            ->estimate(tri, length, P, errors, truePoints);
                                if (st == STATUS_OK && r.status != STATUS_OK)
                                    st = r.status;
                                const bool ps = m == "point-sampling";
                                appendSegmentResult(r, m == "montecarlo" || ps, ps, row);
                                if (r.status == STATUS_OK && r.nonGaussianPoints)
                                {
                                    ++nonGaussian;
                                    worstPointSkewness = std::max(worstPointSkewness, r.pointSkewness);
                                }
                            }
                            rows.push_back(row);
                            status.push_back(st >= 100 ? measurementStatusName(st) : statusName(st));
                        }
    if (tty)
        std::cerr << "\r\033[K" << std::flush;
    writeTable(out, "cells", columns, rows, status);
    if (nonGaussian > 0)
        warnNonGaussianPoints("sweep", "point-sampling", worstPointSkewness, opts.number("max-point-skewness"), nonGaussian);
    return 0;
}

}  // namespace

int cmdSweep(int argc, char** argv)
{
    std::vector<OptionSpec> specs = {
        {"calib", "C", "paper-rig", false, kCalibHelp},
        {"grid", "KIND", "points", false,
         "points: a grid of world points (z, x or x-frac, y, sigma-p); segments: a grid of segments centred at "
         "(x, y, z) (length, orientation, sigma-p), measured with --kind length"},
        {"kind", "K", "length", false, "segments: the measurement (length)"},
        {"length", "LIST", "1", false, "segments: lengths (the calibration's length unit)"},
        {"orientation", "LIST", "x", false, "segments: directions, a list of x, y, z"},
        {"z", "RANGE", "", true, "depths (the calibration's length unit): start:stop:step or a list a,b,c"},
        {"x", "LIST", "", false, "x positions (world frame); default: --x-frac"},
        {"x-frac", "LIST", "0", false,
         "x as a fraction of the half-width of the field all views see at each depth, from its centre (0 = centre, "
         "0.8 = near the edge)"},
        {"y", "LIST", "0", false, "y positions (world frame)"},
        {"method", "M", "linear,unscented", false,
         "linear, unscented, montecarlo (segments also point-sampling, interval-linear, interval-unscented, "
         "ellipsoid), a "
         "comma-separated list, or all"},
        {"output", "OUT", "", true, "one row per grid cell: .csv, .yml, .json or .xml"}};
    for (const OptionSpec& s : errorOptionSpecs())
    {
        OptionSpec t = s;
        if (t.key == "sigma-p")
            t = {"sigma-p", "LIST", "", false, "image point errors sigma_p, px (a list: one grid axis)"};
        specs.push_back(t);
    }
    Options opts("sweep", "Evaluates the chosen methods over a grid of the working volume and writes one row per grid "
                          "cell: the inputs, then per method the bias, sigma and covariance per axis of a point, or the "
                          "mean, bias, sigma and interval of a segment's length (Monte Carlo adds "
                          "standard errors, percentile bounds and the KS statistic; cell i uses the seed --seed + i).",
                 specs);
    if (!opts.parse(argc, argv, 2))
        return 0;
    const std::string out = opts.str("output");
    outputFormat(out, "sweep");
    const std::string grid = opts.str("grid");
    if (grid != "points" && grid != "segments")
        throw UsageError("--grid: '" + grid + "' is not one of points, segments");
    const std::vector<std::string> methods =
        grid == "points" ? methodList(opts, {"linear", "unscented", "montecarlo", "all"})
                         : methodList(opts, {"linear", "unscented", "montecarlo", "point-sampling", "interval-linear",
                                             "interval-unscented", "ellipsoid", "all"});
    const std::vector<double> zs = parseRangeOrList(opts.str("z"), "--z"), ys = parseRangeOrList(opts.str("y"), "--y");
    const bool absoluteX = opts.has("x") && !opts.str("x").empty();
    const std::vector<double> xs = parseRangeOrList(absoluteX ? opts.str("x") : opts.str("x-frac"), absoluteX ? "--x" : "--x-frac");
    const Calibration calib = loadCalibration(opts.str("calib"));
    std::vector<double> sigmas;
    if (opts.has("sigma-p"))
    {
        sigmas = parseRangeOrList(opts.str("sigma-p"), "--sigma-p");
        for (double s : sigmas)
            if (!(s > 0))
                throw UsageError("--sigma-p: every value must be positive");
    }
    if (grid == "segments")
    {
        if (!absoluteX && opts.str("x-frac") != "0")
            throw UsageError("--x-frac: the segment grid takes absolute --x positions");
        return sweepSegments(opts, calib, methods, zs, absoluteX ? xs : std::vector<double>{0.0}, ys, sigmas, out);
    }
    for (const std::string& m : methods)
        makePropagator(m, opts);  // reject bad method parameters before the sweep starts

    std::vector<PointCell> cells;
    for (double z : zs)
        for (double y : ys)
        {
            double xmin = 0, xmax = 0;
            const bool field = absoluteX || commonFieldAtDepth(*calib.model, z, y, xmin, xmax);
            for (double x : xs)
            {
                const double X = absoluteX ? x : (field ? 0.5 * (xmin + xmax) + x * 0.5 * (xmax - xmin)
                                                        : std::numeric_limits<double>::quiet_NaN());
                if (sigmas.empty())
                    cells.push_back({cv::Vec3d(X, y, z), 0.0});
                for (double s : sigmas)
                    cells.push_back({cv::Vec3d(X, y, z), s});
            }
        }

    std::vector<std::string> columns = {"x", "y", "z", "sigma_p"};
    for (const std::string& m : methods)
        for (const std::string& c : pointColumns(m))
            columns.push_back(c);
    std::vector<std::vector<double>> rows;
    std::vector<std::string> status;
    const bool tty = isatty(2);
    for (size_t i = 0; i < cells.size(); ++i)
    {
        if (tty)
            std::cerr << "\rsweep: cell " << i + 1 << "/" << cells.size() << std::flush;
        const PointCell& c = cells[i];
        const InputErrors errors = inputErrors(opts, calib, c.sigmaP);
        std::vector<double> row = {c.X[0], c.X[1], c.X[2], c.sigmaP > 0 ? c.sigmaP : std::sqrt(errors.imagePointCov.at<double>(0, 0))};
        int st = std::isfinite(c.X[0]) ? STATUS_OK : STATUS_OUTSIDE_IMAGE;
        cv::Mat p(1, 2 * calib.model->numViews(), CV_64F);
        for (int v = 0; v < calib.model->numViews() && st == STATUS_OK; ++v)
        {
            cv::Vec2d q;
            st = calib.model->projectPoint(v, c.X, q);
            if (st == STATUS_OK && !calib.model->isInImage(v, cv::Point2d(q[0], q[1])))
                st = STATUS_OUTSIDE_IMAGE;
            p.at<double>(2 * v) = q[0];
            p.at<double>(2 * v + 1) = q[1];
        }
        const cv::Ptr<Triangulator> tri = Triangulator::create(calib.model, errors.imagePointCov);
        for (size_t m = 0; m < methods.size(); ++m)
        {
            // Monte Carlo uses seed + cell index: independent draws per cell, so its errors are independent too.
            cv::Ptr<ErrorPropagator> prop = makePropagator(methods[m], opts);
            if (methods[m] == "montecarlo")
            {
                MonteCarloPropagator::Params mp = prop.dynamicCast<MonteCarloPropagator>()->getParams();
                mp.seed = (int)((mp.seed + (long long)i) % 2147483647);
                prop = MonteCarloPropagator::create(mp);
            }
            PointUncertainty u;
            u.status = st;
            if (st == STATUS_OK)
                u = prop->propagatePoint(tri, p, errors, c.X);
            if (st == STATUS_OK && u.status != STATUS_OK)
                st = u.status;
            appendPointResult(u, methods[m] == "montecarlo", row);
        }
        rows.push_back(row);
        status.push_back(statusName(st));
    }
    if (tty)
        std::cerr << "\r\033[K" << std::flush;
    writeTable(out, "cells", columns, rows, status);
    return 0;
}

}  // namespace su_tool
