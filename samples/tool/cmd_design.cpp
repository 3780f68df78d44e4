// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// `design`: choose a system's design parameters from its predicted error (the "stage of system design" of the
// paper): bounded multi-start simplex (DesignOptimizer) over the varied parameters, the criterion over a
// working volume before and after, the active constraints, the sensitivities, the Monte Carlo check of the
// optimum, and optionally the exhaustive grid for comparison and the per-point maps for the pictures.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>

#include "commands.hpp"
#include "errors_options.hpp"
#include "table_io.hpp"

namespace su_tool {

using namespace cv::stereo_uncertainty;

namespace {

struct Range3
{
    double lo, hi;
    int count;
};

//! "LO:HI:N" of --volume's axis `axis`.
Range3 parseAxis(const std::string& text, const std::string& axis)
{
    const std::vector<std::string> f = split(text, ':');
    if (f.size() != 3)
        throw UsageError("--volume: the " + axis + " axis must be LO:HI:N (mm, mm, points), got '" + text + "'");
    Range3 r{parseNumber(f[0], "--volume (" + axis + " LO)"), parseNumber(f[1], "--volume (" + axis + " HI)"), 0};
    const double n = parseNumber(f[2], "--volume (" + axis + " N)");
    if (!(n >= 1 && n <= 1000 && n == std::floor(n)))
        throw UsageError("--volume: the " + axis + " axis' point count must be a whole number in [1, 1000], got " + f[2]);
    r.count = (int)n;
    return r;
}

//! --volume: "X0:X1:NX,Y0:Y1:NY,Z0:Z1:NZ" (a box on a grid) or a CSV file with columns x,y,z.
cv::Mat parseVolume(const std::string& text)
{
    const std::vector<std::string> parts = split(text, ',');
    if (parts.size() == 3 && text.find(':') != std::string::npos)
    {
        const Range3 x = parseAxis(parts[0], "x"), y = parseAxis(parts[1], "y"), z = parseAxis(parts[2], "z");
        return workingVolumeGrid(cv::Vec3d(x.lo, y.lo, z.lo), cv::Vec3d(x.hi, y.hi, z.hi),
                                 cv::Vec3i(x.count, y.count, z.count));
    }
    const Table t = readCsvTable(text, {"x", "y", "z"});
    if (t.rows.empty())
        throw UsageError("--volume: " + text + " holds no points");
    cv::Mat V((int)t.rows.size(), 3, CV_64F);
    for (int j = 0; j < V.rows; ++j)
        for (int a = 0; a < 3; ++a)
            V.at<double>(j, a) = t.rows[j][a];
    return V;
}

struct Assignment
{
    std::string name, value;
};

//! "NAME=VALUE,NAME=VALUE" of option `what`.
std::vector<Assignment> parseAssignments(const std::string& text, const std::string& what)
{
    std::vector<Assignment> out;
    if (text.empty())
        return out;
    for (const std::string& item : split(text, ','))
    {
        const size_t eq = item.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
            throw UsageError(what + ": '" + item + "' must be NAME=VALUE");
        out.push_back({item.substr(0, eq), item.substr(eq + 1)});
    }
    return out;
}

//! The start design of --system with --fixed applied (design variables, and the envelope limits).
cv::Ptr<SystemDesign> startDesign(const std::string& system, const std::vector<Assignment>& fixed)
{
    cv::Ptr<SystemDesign> d;
    RigDesign::Params rp;
    EndoscopeDesign::Params ep;
    std::vector<Assignment> variables;
    for (const Assignment& a : fixed)
    {
        const double v = parseNumber(a.value, "--fixed (" + a.name + ")");
        if (system == "rig" && a.name == "housing_width")
            rp.housingWidth = v;
        else if (system == "rig" && a.name == "max_width")
            rp.maxWidth = v;
        else if (system == "endoscope" && a.name == "max_diameter")
            ep.maxDiameter = v;
        else
            variables.push_back(a);
    }
    if (system == "rig")
        d = RigDesign::create(rp);
    else if (system == "endoscope")
        d = EndoscopeDesign::create(ep);
    else
        throw UsageError("--system: must be rig or endoscope, got '" + system + "'");
    cv::Mat values;
    d->getVariables(values);
    const std::vector<cv::String> names = d->variableNames();
    for (const Assignment& a : variables)
    {
        int index = -1;
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == a.name)
                index = (int)i;
        if (index < 0)
        {
            std::string list;
            for (const cv::String& n : names)
                list += n + ", ";
            list += system == "rig" ? "housing_width, max_width" : "max_diameter";
            throw UsageError("--fixed: '" + a.name + "' is not a parameter of the " + system + "; its parameters are " + list);
        }
        values.at<double>(index) = parseNumber(a.value, "--fixed (" + a.name + ")");
    }
    return d->withVariables(values);
}

DesignCriterion parseCriterion(const Options& opts)
{
    DesignCriterion c;
    const std::string q = opts.str("criterion"), s = opts.str("statistic"), m = opts.str("method");
    if (q == "sigma_z")
        c.quantity = DESIGN_SIGMA_Z;
    else if (q == "sigma_3d")
        c.quantity = DESIGN_SIGMA_3D;
    else if (q == "segment")
        c.quantity = DESIGN_SEGMENT_INTERVAL;
    else
        throw UsageError("--criterion: must be sigma_z, sigma_3d or segment, got '" + q + "'");
    if (s == "max")
        c.statistic = DESIGN_MAXIMUM;
    else if (s == "p95")
        c.statistic = DESIGN_PERCENTILE_95;
    else
        throw UsageError("--statistic: must be max or p95, got '" + s + "'");
    if (m == "linear")
        c.method = METHOD_LINEARIZATION;
    else if (m == "unscented")
        c.method = METHOD_UNSCENTED;
    else
        throw UsageError("--method: must be linear or unscented, got '" + m + "'");
    const std::vector<std::string> seg = split(opts.str("segment"), ',');
    if (seg.size() != 4)
        throw UsageError("--segment: must be LENGTH,DX,DY,DZ (mm, direction), got '" + opts.str("segment") + "'");
    c.segmentLength = parseNumber(seg[0], "--segment (length)");
    c.segmentDirection = cv::Vec3d(parseNumber(seg[1], "--segment (dx)"), parseNumber(seg[2], "--segment (dy)"),
                                   parseNumber(seg[3], "--segment (dz)"));
    c.probability = probabilityOption(opts);
    return c;
}

std::string quantityName(int q)
{
    return q == DESIGN_SIGMA_Z ? "sigma_z" : q == DESIGN_SIGMA_3D ? "sigma_3d" : "segment";
}

double secondsSince(const std::chrono::steady_clock::time_point& t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void writeEvaluation(cv::FileStorage& fs, const char* key, const DesignEvaluation& e)
{
    fs << key << "{";
    fs << "feasible" << (int)(e.violations == DESIGN_FEASIBLE);
    if (e.violations == DESIGN_FEASIBLE)
        fs << "criterion" << e.value << "envelope" << e.envelope;
    else
        fs << "violations" << designViolationNames(e.violations) << "reason" << e.reason;
    fs << "}";
}

//! The variables of a design as a map name: value.
void writeVariables(cv::FileStorage& fs, const char* key, const SystemDesign& d)
{
    cv::Mat v;
    d.getVariables(v);
    const std::vector<cv::String> names = d.variableNames();
    fs << key << "{";
    for (size_t i = 0; i < names.size(); ++i)
        fs << names[i] << v.at<double>((int)i);
    fs << "}";
}

}  // namespace

int cmdDesign(int argc, char** argv)
{
    std::vector<OptionSpec> specs = {
        {"system", "rig|endoscope", "", true,
         "the parametric system: rig (baseline mm, toe_in rad, focal_length mm, pixel_pitch mm, image_width px, "
         "image_height px, k1, k2, k3; default the paper's rig) or endoscope (prism_angle rad, glass_index, "
         "plane1_z mm, ridge_z mm, focal_length mm, pixel_pitch mm, image_width px, image_height px, k1, k2; "
         "default the canonical endoscope)"},
        {"vary", "NAME=LO:HI,...", "", true, "the varied parameters and their bounds (the parameters' units)"},
        {"fixed", "NAME=V,...", "", false,
         "parameters set instead of the defaults; also housing_width and max_width (rig, mm) or max_diameter "
         "(endoscope, mm), the envelope limit (0 = none)"},
        {"volume", "X0:X1:NX,Y0:Y1:NY,Z0:Z1:NZ|FILE.csv", "", true,
         "the working volume: a box on a grid (mm, points per axis) or a CSV file with columns x,y,z (mm)"},
        {"criterion", "Q", "sigma_z", false,
         "the per-point quantity: sigma_z, sigma_3d (sqrt trace), or segment (the half-width of the interval of "
         "--probability of a test segment's length, see --segment)"},
        {"statistic", "S", "max", false, "over the working volume: max or p95 (95th percentile)"},
        {"segment", "L,DX,DY,DZ", "10,1,0,0", false, "the test segment: length (mm) and direction"},
        {"method", "M", "linear", false, "the criterion's propagator: linear (default, the fast inner loop) or unscented"},
        {"starts", "N", "3", false, "simplex starts (the start design, then Halton points of the box)"},
        {"max-evals", "N", "40", false, "evaluations per simplex run"},
        {"grid", "N", "", false,
         "also search the exhaustive grid of N values per varied parameter (the comparison of the issue: N = 50)"},
        {"maps-output", "FILE.csv", "", false,
         "the criterion's quantity at every point of the volume for the start and the optimized design: "
         "x,y,z,start,optimized,status"},
        {"model-output", "FILE.yml", "", false,
         "also write the optimized system as a calibration file (readable by --calib of the other subcommands)"},
        {"output", "FILE.json", "", true, "the result: .json, .yml or .xml"}};
    for (const OptionSpec& s : errorOptionSpecs())
        if (s.key == "sigma-p" || s.key == "image-cov" || s.key == "calib-cov" || s.key == "seed" || s.key == "probability")
            specs.push_back(s);
        else if (s.key == "samples")
            specs.push_back({"samples", "N", "20000", false, "Monte Carlo samples of the check of the optimum (0: none)"});
    Options opts("design",
                 "Chooses a system's design parameters from its predicted error: minimizes a criterion over a working "
                 "volume (by linearization, in parallel over the points) with cv::DownhillSolver from several starts "
                 "within the bounds, subject to visibility of the volume, total internal reflection in the prism and "
                 "the envelope limit; reports the criterion before and after, the active constraints, the "
                 "sensitivities, and the Monte Carlo check of the optimum.",
                 specs);
    if (!opts.parse(argc, argv, 2))
        return 0;
    const std::string out = opts.str("output"), fmt = outputFormat(out);
    if (fmt == "csv")
        throw UsageError(out + ": design writes a structured file: use .json, .yml or .xml");
    const std::string system = opts.str("system");
    const cv::Ptr<SystemDesign> start = startDesign(system, parseAssignments(opts.str("fixed"), "--fixed"));
    DesignProblem problem;
    problem.start = start;
    for (const Assignment& a : parseAssignments(opts.str("vary"), "--vary"))
    {
        const std::vector<std::string> b = split(a.value, ':');
        if (b.size() != 2)
            throw UsageError("--vary: '" + a.name + "=" + a.value + "' must be NAME=LO:HI");
        problem.variables.push_back(a.name);
        problem.lower.push_back(parseNumber(b[0], "--vary (" + a.name + " LO)"));
        problem.upper.push_back(parseNumber(b[1], "--vary (" + a.name + " HI)"));
    }
    if (problem.variables.empty())
        throw UsageError("--vary: name at least one parameter");
    problem.volumePoints = parseVolume(opts.str("volume"));
    problem.criterion = parseCriterion(opts);
    Calibration calib;
    calib.model = start->createModel();
    problem.errors = inputErrors(opts, calib);
    DesignOptimizer::Params op;
    const long long starts = opts.integer("starts"), maxEvals = opts.integer("max-evals");
    if (starts < 1 || starts > 1000)
        throw UsageError("--starts: must be between 1 and 1000, got " + opts.str("starts"));
    if (maxEvals < 3 || maxEvals > 100000)
        throw UsageError("--max-evals: must be between 3 and 10^5, got " + opts.str("max-evals"));
    op.numStarts = (int)starts;
    op.criteria.maxCount = (int)maxEvals;
    const cv::Ptr<DesignOptimizer> optimizer = DesignOptimizer::create(op);
    const long long samples = opts.integer("samples"), seed = opts.integer("seed");
    if (samples != 0 && (samples < 100 || samples > 100000000))
        throw UsageError("--samples: must be 0 or between 100 and 10^8, got " + opts.str("samples"));
    if (seed < 0 || seed > 2147483647)
        throw UsageError("--seed: must be between 0 and 2^31-1, got " + opts.str("seed"));
    int gridCount = 0;
    if (opts.has("grid"))
    {
        const long long g = opts.integer("grid");
        if (g < 2 || std::pow((double)g, (double)problem.variables.size()) > 1e6)
            throw UsageError("--grid: must be >= 2 with at most 10^6 designs, got " + opts.str("grid"));
        gridCount = (int)g;
    }

    DesignResult r;
    double seconds = 0;
    withProgress("design", [&] {
        const auto t0 = std::chrono::steady_clock::now();
        r = optimizer->optimize(problem);
        seconds = secondsSince(t0);
    });
    if (!r.feasible)
        throw UsageError(r.message);
    DesignResult grid;
    double gridSeconds = 0;
    if (gridCount)
        withProgress("grid", [&] {
            const auto t0 = std::chrono::steady_clock::now();
            grid = optimizer->gridSearch(problem, std::vector<int>(problem.variables.size(), gridCount));
            gridSeconds = secondsSince(t0);
        });
    DesignMonteCarloCheck mc;
    if (samples)
    {
        MonteCarloPropagator::Params mp;
        mp.numSamples = (int)samples;
        mp.seed = (int)seed;
        withProgress("montecarlo", [&] {
            mc = checkDesignByMonteCarlo(r.design, problem.volumePoints, problem.criterion, problem.errors, mp);
        });
    }

    const std::vector<cv::String> units = start->variableUnits();
    cv::stereo_uncertainty::AtomicFileWriter file(out);
    {
        cv::FileStorage fs(file.temporaryName(), fileStorageFlags(fmt));
        if (!fs.isOpened())
            throw UsageError(out + ": cannot open the file for writing");
        fs << "system" << system;
        fs << "criterion" << "{" << "quantity" << quantityName(problem.criterion.quantity)
           << "statistic" << opts.str("statistic") << "method" << opts.str("method");
        if (problem.criterion.quantity == DESIGN_SEGMENT_INTERVAL)
            fs << "segment_length" << problem.criterion.segmentLength << "probability" << problem.criterion.probability;
        if (problem.errors.imagePointCov.total() == 1)
            fs << "sigma_p" << std::sqrt(problem.errors.imagePointCov.at<double>(0));
        fs << "calibration_error" << (int)!problem.errors.paramCov.empty() << "unit" << "mm" << "}";
        fs << "volume_points" << problem.volumePoints.rows;
        cv::Mat startValues;
        start->getVariables(startValues);
        fs << "variables" << "[";
        for (size_t i = 0; i < problem.variables.size(); ++i)
        {
            const int idx = start->variableIndex(problem.variables[i]);
            fs << "{" << "name" << problem.variables[i] << "unit" << units[idx] << "lower" << problem.lower[i]
               << "upper" << problem.upper[i] << "start" << startValues.at<double>(idx) << "optimum" << r.values[i];
            if (std::isfinite(r.sensitivities[i]))
                fs << "sensitivity" << r.sensitivities[i];  // mm per the variable's unit
            fs << "}";
        }
        fs << "]";
        writeEvaluation(fs, "before", r.before);
        writeEvaluation(fs, "after", r.after);
        if (r.before.violations == DESIGN_FEASIBLE)
            fs << "improvement" << 1 - r.after.value / r.before.value;
        fs << "active_constraints" << "[";
        for (const cv::String& a : r.activeConstraints)
            fs << a;
        fs << "]";
        fs << "sensitivities" << "{";
        for (size_t i = 0; i < problem.variables.size(); ++i)
            if (std::isfinite(r.sensitivities[i]))
                fs << problem.variables[i] << r.sensitivities[i];
        fs << "}";
        fs << "evaluations" << r.numEvaluations << "seconds" << seconds;
        writeVariables(fs, "start_design", *start);
        writeVariables(fs, "optimized_design", *r.design);
        if (samples)
        {
            fs << "monte_carlo" << "{" << "status" << statusName(mc.status);
            if (mc.status == STATUS_OK)
                fs << "predicted" << mc.predicted << "monte_carlo" << mc.monteCarlo << "stderr" << mc.stderrMonteCarlo
                   << "tolerance" << mc.tolerance << "agrees" << (int)mc.agrees;
            fs << "samples" << mc.numSamples << "failed" << mc.numFailed << "}";
        }
        if (gridCount)
        {
            fs << "grid" << "{" << "count_per_variable" << gridCount << "evaluations" << grid.numEvaluations
               << "seconds" << gridSeconds << "feasible" << (int)grid.feasible;
            if (grid.feasible)
                fs << "criterion" << grid.after.value << "values" << grid.values
                   << "optimizer_over_grid" << r.after.value / grid.after.value
                   << "time_ratio" << seconds / gridSeconds;
            fs << "}";
        }
        fs.release();
    }
    if (opts.has("model-output"))
    {
        const std::string mo = opts.str("model-output");
        if (outputFormat(mo) == "csv")
            throw UsageError("--model-output: " + mo + " must be a .yml, .json or .xml file");
        Calibration optimized;
        optimized.model = r.design->createModel();
        optimized.unit = "mm";  // the design variables' lengths are mm (variableUnits())
        writeCalibration(mo, optimized);  // itself written to a temporary file and renamed
    }
    if (opts.has("maps-output"))
    {
        const std::string mo = opts.str("maps-output");
        if (outputFormat(mo) != "csv")
            throw UsageError("--maps-output: " + mo + " must be a .csv file");
        const DesignEvaluation& b = r.before;
        const DesignEvaluation& a = r.after;
        std::vector<std::vector<double>> rows;
        std::vector<std::string> status;
        for (int j = 0; j < problem.volumePoints.rows; ++j)
        {
            const double* X = problem.volumePoints.ptr<double>(j);
            rows.push_back({X[0], X[1], X[2], b.pointValues.at<double>(j), a.pointValues.at<double>(j)});
            const int sb = b.pointStatus.at<int>(j), sa = a.pointStatus.at<int>(j);
            status.push_back(sb == STATUS_OK && sa == STATUS_OK ? "ok"
                                                                : "start:" + statusName(sb) + ";optimized:" + statusName(sa));
        }
        writeTable(mo, "maps", {"x", "y", "z", "start", "optimized"}, rows, status);
    }
    file.commit();

    std::cout << cv::format("%s design, %s (%s) over %d points: ", system.c_str(),
                            quantityName(problem.criterion.quantity).c_str(), opts.str("statistic").c_str(),
                            problem.volumePoints.rows);
    if (r.before.violations == DESIGN_FEASIBLE)
        std::cout << cv::format("start %.6g mm", r.before.value);
    else
        std::cout << "start infeasible (" << designViolationNames(r.before.violations) << ")";
    std::cout << cv::format(" -> optimized %.6g mm in %d evaluations (%.2f s)\n", r.after.value, r.numEvaluations, seconds);
    for (size_t i = 0; i < problem.variables.size(); ++i)
        std::cout << cv::format("  %-14s %.6g %s (bounds %g:%g), d criterion/d %s = %.4g mm/%s\n",
                                problem.variables[i].c_str(), r.values[i], units[start->variableIndex(problem.variables[i])].c_str(),
                                problem.lower[i], problem.upper[i], problem.variables[i].c_str(), r.sensitivities[i],
                                units[start->variableIndex(problem.variables[i])].c_str());
    std::cout << "  active constraints:";
    for (const cv::String& a : r.activeConstraints)
        std::cout << " " << a;
    std::cout << (r.activeConstraints.empty() ? " none\n" : "\n");
    if (samples && mc.status == STATUS_OK)
        std::cout << cv::format("  Monte Carlo (%d samples): %.6g mm +- %.2g (tolerance %.2g): %s\n", mc.numSamples,
                                mc.monteCarlo, mc.stderrMonteCarlo, mc.tolerance, mc.agrees ? "agrees" : "DISAGREES");
    if (gridCount && grid.feasible)
        std::cout << cv::format("  grid %d^%d: best %.6g mm in %d evaluations (%.2f s); optimizer/grid = %.4f, time ratio %.3f\n",
                                gridCount, (int)problem.variables.size(), grid.after.value, grid.numEvaluations,
                                gridSeconds, r.after.value / grid.after.value, seconds / gridSeconds);
    return 0;
}

}  // namespace su_tool
