// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The options every error-estimation subcommand shares (point, triangulate --method, measure, sweep): the
// image and calibration errors, the methods and their parameters.
#ifndef STEREO_UNCERTAINTY_TOOL_ERRORS_OPTIONS_HPP
#define STEREO_UNCERTAINTY_TOOL_ERRORS_OPTIONS_HPP

#include <functional>
#include <string>
#include <vector>

#include "opencv2/stereo_uncertainty.hpp"
#include "options.hpp"

namespace su_tool {

//! The option specs: sigma-p, image-cov, calib-cov, samples, seed, alpha, beta, kappa, probability.
std::vector<OptionSpec> errorOptionSpecs();

/** The image and calibration errors the options describe (--calib-cov without a value: the calibration's own).
With sigmaP > 0 that sigma_p (px) is used instead of --sigma-p / --image-cov (a sweep's grid axis). */
cv::stereo_uncertainty::InputErrors inputErrors(const Options& opts, const cv::stereo_uncertainty::Calibration& calib,
                                                double sigmaP = 0);

/** A propagator of a method name ("linear", "unscented", "montecarlo", "point-sampling") with the options'
parameters; a sampling propagator keeps its samples when keepSamples. */
cv::Ptr<cv::stereo_uncertainty::ErrorPropagator> makePropagator(const std::string& method, const Options& opts,
                                                               bool keepSamples = false);

/** A measurement propagator for a method name of `measure`/`sweep`: linear, unscented, montecarlo (moments),
point-sampling (the UT's points' Gaussian sampled through r), interval-linear, interval-unscented (the paper's
interval analysis), ellipsoid (the exact range over the UT's
confidence ellipsoid), with the options' parameters and probability P. */
cv::Ptr<cv::stereo_uncertainty::MeasurementPropagator> makeMeasurementPropagator(const std::string& method,
                                                                               const Options& opts, double probability);

//! --method: the listed method names ("all" = linear, unscented, montecarlo); `allowed` are the accepted names.
std::vector<std::string> methodList(const Options& opts, const std::vector<std::string>& allowed);

//! --probability in (0, 1).
double probabilityOption(const Options& opts);

//! Parses "x,y,z" (mm) or throws UsageError naming the option.
cv::Vec3d parsePoint(const std::string& text, const std::string& what);

/** The stderr warning of point sampling's Gaussian-points check (MeasurementUncertainty::nonGaussianPoints):
"<command>: warning: <method>: ...", one line; `cells` > 1 says how many rows of a table are flagged. */
void warnNonGaussianPoints(const std::string& command, const std::string& method, double pointSkewness, double limit,
                           int cells = 1);

/** Runs `work`; while it runs longer than a second, and only when stderr is a terminal, a progress line
"<label>: <elapsed> s" is rewritten on stderr about every second (and erased at the end). */
void withProgress(const std::string& label, const std::function<void()>& work);

}  // namespace su_tool

#endif
