// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The error budget in the tool (`point --budget`, `measure --budget`): a node of the structured output, a
// CSV table for the bar chart, and a table on stdout.
#ifndef STEREO_UNCERTAINTY_TOOL_BUDGET_OUTPUT_HPP
#define STEREO_UNCERTAINTY_TOOL_BUDGET_OUTPUT_HPP

#include <ostream>
#include <string>

#include "opencv2/stereo_uncertainty.hpp"
#include "options.hpp"

namespace su_tool {

//! The --budget option spec ([FILE.csv]: also write the budget table there).
OptionSpec budgetOptionSpec();

/** The budget of the true points (and measurement) for the options' errors; throws UsageError when the
budget cannot be computed (its status). */
cv::stereo_uncertainty::ErrorBudget budgetOrFail(const cv::Ptr<cv::stereo_uncertainty::Triangulator>& tri,
                                                 const cv::Mat& truePoints,
                                                 const cv::stereo_uncertainty::InputErrors& errors,
                                                 const cv::Ptr<cv::stereo_uncertainty::Measurement>& measurement);

/** Writes node "budget": output_unit, outputs, total, correlation, groups [{name, variance, share}], inputs
[{name, unit, group, sigma, sensitivity}] (sensitivity in output unit per input unit, one per output). */
void writeBudget(cv::FileStorage& fs, const cv::stereo_uncertainty::ErrorBudget& b);

/** The budget as CSV, one row per (group, output): group,output,variance,share,sigma_contribution; the rows
"correlation" and "total" last. Written atomically. */
void writeBudgetCsv(const std::string& path, const cv::stereo_uncertainty::ErrorBudget& b);

//! The shares per group and output, as a table, then the largest sensitivities of the last output.
void printBudget(std::ostream& os, const cv::stereo_uncertainty::ErrorBudget& b);

}  // namespace su_tool

#endif
