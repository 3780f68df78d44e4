// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "errors_options.hpp"

#include <atomic>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <thread>
#include <unistd.h>

namespace su_tool {

using namespace cv::stereo_uncertainty;

std::vector<OptionSpec> errorOptionSpecs()
{
    return {
        {"sigma-p", "S", "", false, "image point error sigma_p, px (default: the calibration file's, else 1)"},
        {"image-cov", "FILE", "", false,
         "image point covariance from a file (node image_point_covariance or image_point_sigma)"},
        {"calib-cov", "[FILE]", "", false,
         "include calibration error: Sigma_k from FILE (nodes calibration_covariance or calibration_std_deviations), "
         "or, with no value, the calibration file's own"},
        {"samples", "N", "100000", false, "Monte Carlo samples"},
        {"point-samples", "N", "4096", false,
         "point-sampling: samples of the points' joint Gaussian (the UT's, with --alpha --beta --kappa)"},
        {"max-point-skewness", "S", "0.4", false,
         "point-sampling: the limit of its Gaussian-points check; above it the result is flagged non_gaussian_points "
         "(still returned) and a warning is printed"},
        {"seed", "K", "20181206", false, "Monte Carlo (and point-sampling) random seed"},
        {"alpha", "A", "1", false, "unscented transform alpha"},
        {"beta", "B", "0", false, "unscented transform beta"},
        {"kappa", "K", "4", false, "unscented transform kappa"},
        {"probability", "P", "0.9545", false, "probability of the intervals"},
    };
}

double probabilityOption(const Options& opts)
{
    const double p = opts.number("probability");
    if (!(p > 0 && p < 1))
        throw UsageError("--probability: must be in (0, 1), got " + opts.str("probability"));
    return p;
}

/** The sampling parameters of a method that samples: the count of option `countOption` (in [2, 10^8]), --seed
(in [0, 2^31 - 1]), --probability, and whether to keep the samples. */
template <class Params>
Params samplingParams(const Options& opts, const std::string& countOption, bool keepSamples)
{
    Params p;
    const long long n = opts.integer(countOption);
    if (n < 2 || n > 100000000)
        throw UsageError("--" + countOption + ": must be between 2 and 10^8, got " + opts.str(countOption));
    p.numSamples = (int)n;
    const long long seed = opts.integer("seed");
    if (seed < 0 || seed > 2147483647)
        throw UsageError("--seed: must be between 0 and 2^31-1, got " + opts.str("seed"));
    p.seed = (int)seed;
    p.probability = probabilityOption(opts);
    p.keepSamples = keepSamples;
    return p;
}

InputErrors inputErrors(const Options& opts, const Calibration& calib, double sigmaP)
{
    const int n = calib.model->numViews();
    InputErrors e;
    if (opts.has("sigma-p") && opts.has("image-cov"))
        throw UsageError("--sigma-p and --image-cov: give one of them");
    if (sigmaP > 0)
        e.imagePointCov = cv::Mat(1, 1, CV_64F, cv::Scalar(sigmaP * sigmaP));
    else if (opts.has("sigma-p"))
    {
        const double s = opts.number("sigma-p");
        if (!(s > 0))
            throw UsageError("--sigma-p: must be positive, got " + opts.str("sigma-p"));
        e.imagePointCov = cv::Mat(1, 1, CV_64F, cv::Scalar(s * s));
    }
    else if (opts.has("image-cov"))
        e.imagePointCov = readImagePointCovariance(opts.str("image-cov"), n);
    else if (!calib.imagePointCovariance.empty())
        e.imagePointCov = calib.imagePointCovariance;
    else
        e.imagePointCov = cv::Mat(1, 1, CV_64F, cv::Scalar(1.0));
    if (opts.has("calib-cov"))
    {
        if (opts.str("calib-cov").empty())
        {
            if (calib.paramCovariance.empty())
                throw UsageError("--calib-cov: the calibration has no covariance (give a file: --calib-cov FILE)");
            e.paramCov = calib.paramCovariance;
        }
        else
            e.paramCov = readParamCovariance(opts.str("calib-cov"), calib.model);
    }
    return e;
}

cv::Ptr<ErrorPropagator> makePropagator(const std::string& method, const Options& opts, bool keepSamples)
{
    if (method == "linear")
        return LinearizationPropagator::create();
    if (method == "unscented")
    {
        UnscentedPropagator::Params p;
        p.alpha = opts.number("alpha");
        p.beta = opts.number("beta");
        p.kappa = opts.number("kappa");
        return UnscentedPropagator::create(p);
    }
    if (method == "montecarlo")
        return MonteCarloPropagator::create(samplingParams<MonteCarloPropagator::Params>(opts, "samples", keepSamples));
    if (method == "point-sampling")
    {
        PointSamplingPropagator::Params p = samplingParams<PointSamplingPropagator::Params>(opts, "point-samples", keepSamples);
        p.maxPointSkewness = opts.number("max-point-skewness");
        if (!(p.maxPointSkewness >= 0) || !std::isfinite(p.maxPointSkewness))
            throw UsageError("--max-point-skewness: must be a finite number >= 0, got " + opts.str("max-point-skewness"));
        return PointSamplingPropagator::create(p, makePropagator("unscented", opts));
    }
    throw UsageError("unknown method '" + method + "'");
}

void warnNonGaussianPoints(const std::string& command, const std::string& method, double pointSkewness, double limit,
                           int cells)
{
    std::cerr << "stereo_uncertainty " << command << ": warning: " << method << ": "
              << (cells > 1 ? std::to_string(cells) + " rows have non-Gaussian points (largest point_skewness "
                            : std::string("the points are not Gaussian (point_skewness "))
              << cv::format("%.2f > --max-point-skewness %g", pointSkewness, limit)
              << "): its mean may be off by more than 0.05 sigma; check with --method montecarlo" << std::endl;
}

cv::Ptr<MeasurementPropagator> makeMeasurementPropagator(const std::string& method, const Options& opts,
                                                         double probability)
{
    MeasurementPropagator::Params p;
    p.probability = probability;
    std::string base = method;
    if (method == "interval-linear" || method == "interval-unscented")
    {
        p.analysis = ANALYSIS_INTERVAL;
        base = method.substr(9);  // "linear" or "unscented"
    }
    else if (method == "ellipsoid")
    {
        p.analysis = ANALYSIS_ELLIPSOID;
        base = "unscented";
    }
    return MeasurementPropagator::create(makePropagator(base, opts), p);
}

std::vector<std::string> methodList(const Options& opts, const std::vector<std::string>& allowed)
{
    const std::string m = opts.str("method");
    std::string names;
    for (const std::string& a : allowed)
        names += (names.empty() ? "" : "|") + a;
    if (m == "all")
    {
        std::vector<std::string> all;
        for (const std::string& a : allowed)
            if (a != "all")
                all.push_back(a);
        return all;
    }
    std::vector<std::string> out;
    for (const std::string& part : split(m, ','))
    {
        if (std::find(allowed.begin(), allowed.end(), part) == allowed.end() || part == "all")
            throw UsageError("--method: '" + part + "' is not one of " + names);
        out.push_back(part);
    }
    return out;
}

cv::Vec3d parsePoint(const std::string& text, const std::string& what)
{
    const std::vector<std::string> parts = split(text, ',');
    if (parts.size() != 3)
        throw UsageError(what + ": '" + text + "' is not x,y,z");
    return cv::Vec3d(parseFiniteNumber(parts[0], what), parseFiniteNumber(parts[1], what),
                     parseFiniteNumber(parts[2], what));
}

void withProgress(const std::string& label, const std::function<void()>& work)
{
    if (!isatty(2))
    {
        work();
        return;
    }
    std::mutex mutex;
    std::condition_variable cv;
    bool done = false, printed = false;
    const auto start = std::chrono::steady_clock::now();
    std::thread ticker([&] {
        std::unique_lock<std::mutex> lock(mutex);
        while (!cv.wait_for(lock, std::chrono::seconds(1), [&] { return done; }))
        {
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            std::cerr << "\r" << label << ": " << cv::format("%.0f", s) << " s" << std::flush;
            printed = true;
        }
        if (printed)
            std::cerr << "\r\033[K" << std::flush;
    });
    try
    {
        work();
    }
    catch (...)
    {
        {
            std::lock_guard<std::mutex> lock(mutex);
            done = true;
        }
        cv.notify_all();
        ticker.join();
        throw;
    }
    {
        std::lock_guard<std::mutex> lock(mutex);
        done = true;
    }
    cv.notify_all();
    ticker.join();
}

}  // namespace su_tool
