// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "budget_output.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

#include "table_io.hpp"

namespace su_tool {

using namespace cv::stereo_uncertainty;

OptionSpec budgetOptionSpec()
{
    return {"budget", "[FILE.csv]", "", false,
            "also the error budget (linearization): each input group's share of the variance and the sensitivities "
            "(mm per px, per mrad, per mm); with FILE.csv also the table group,output,variance,share"};
}

ErrorBudget budgetOrFail(const cv::Ptr<Triangulator>& tri, const cv::Mat& truePoints, const InputErrors& errors,
                         const cv::Ptr<Measurement>& measurement)
{
    const ErrorBudget b = computeErrorBudget(tri, truePoints, errors, measurement);
    if (b.status != STATUS_OK)
        throw UsageError("--budget: the budget cannot be computed (" +
                         (measurement ? measurementStatusName(b.status) : statusName(b.status)) + ")");
    return b;
}

void writeBudget(cv::FileStorage& fs, const ErrorBudget& b)
{
    const int d = (int)b.outputs.size();
    auto row = [&](const cv::Mat& m, int r) {
        return std::vector<double>(m.ptr<double>(r), m.ptr<double>(r) + m.cols);
    };
    fs << "budget" << "{";
    fs << "method" << "linear" << "output_unit" << b.outputUnit;
    fs << "outputs" << "[";
    for (const cv::String& o : b.outputs)
        fs << o;
    fs << "]";
    fs << "total" << row(b.total, 0) << "correlation" << row(b.correlation, 0);
    fs << "groups" << "[";
    for (int g = 0; g < (int)b.groups.size(); ++g)
        fs << "{" << "name" << b.groups[g] << "variance" << row(b.variances, g) << "share" << row(b.shares, g) << "}";
    fs << "]";
    fs << "inputs" << "[";
    for (size_t i = 0; i < b.inputs.size(); ++i)
    {
        std::vector<double> s(d);
        for (int a = 0; a < d; ++a)
            s[a] = b.sensitivities.at<double>((int)i, a);
        const int g = b.inputGroups[i];
        fs << "{" << "name" << b.inputs[i] << "unit" << b.inputUnits[i] << "group" << (g >= 0 ? b.groups[g] : cv::String(""))
           << "sigma" << b.inputSigmas.at<double>((int)i) << "sensitivity" << s << "}";
    }
    fs << "]";
    fs << "}";
}

void writeBudgetCsv(const std::string& path, const ErrorBudget& b)
{
    if (outputFormat(path) != "csv")
        throw UsageError("--budget: " + path + " must be a .csv file");
    cv::stereo_uncertainty::AtomicFileWriter file(path);
    {
        std::ofstream os(file.temporaryName());
        if (!os)
            throw UsageError(path + ": cannot open the file for writing");
        os << "group,output,variance,share,sigma\n";
        auto line = [&](const std::string& group, int a, double variance) {
            const double total = b.total.at<double>(a);
            os << group << "," << b.outputs[a] << "," << cv::format("%.17g,%.17g,%.17g", variance,
                                                                      total > 0 ? variance / total : 0.0,
                                                                      std::sqrt(std::max(0.0, variance)))
               << "\n";
        };
        for (int a = 0; a < (int)b.outputs.size(); ++a)
        {
            for (int g = 0; g < (int)b.groups.size(); ++g)
                line(b.groups[g], a, b.variances.at<double>(g, a));
            line("correlation", a, b.correlation.at<double>(a));
            line("total", a, b.total.at<double>(a));
        }
        if (!os.flush())
            throw UsageError(path + ": write failed");
    }
    file.commit();
}

void printBudget(std::ostream& os, const ErrorBudget& b)
{
    const int d = (int)b.outputs.size();
    os << "error budget (linearization): share of the variance\n";
    os << cv::format("%-18s", "group");
    for (int a = 0; a < d; ++a)
        os << cv::format(" %10s", b.outputs[a].c_str());
    os << "\n";
    for (int g = 0; g < (int)b.groups.size(); ++g)
    {
        os << cv::format("%-18s", b.groups[g].c_str());
        for (int a = 0; a < d; ++a)
            os << cv::format(" %9.2f%%", 100 * b.shares.at<double>(g, a));
        os << "\n";
    }
    os << cv::format("%-18s", (std::string("sigma, ") + b.outputUnit).c_str());
    for (int a = 0; a < d; ++a)
        os << cv::format(" %10.4g", std::sqrt(std::max(0.0, b.total.at<double>(a))));
    os << "\n";
    // The inputs that move the last output (z of a point, or the measurement) most: sensitivity x sigma.
    const int a = d - 1;
    auto effect = [&](int i) { return std::abs(b.sensitivities.at<double>(i, a)) * b.inputSigmas.at<double>(i); };
    std::vector<int> order;
    for (int i = 0; i < (int)b.inputs.size(); ++i)
        if (b.inputSigmas.at<double>(i) > 0)
            order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](int i, int j) { return effect(i) > effect(j); });
    os << "largest effects on " << b.outputs[a] << " (sensitivity x sigma):";
    for (int k = 0; k < std::min<int>(5, (int)order.size()); ++k)
    {
        const int i = order[k];
        os << cv::format("%s %s %.4g %s/%s x %.3g = %.3g %s", k ? "," : "", b.inputs[i].c_str(),
                         b.sensitivities.at<double>(i, a), b.outputUnit.c_str(), b.inputUnits[i].c_str(),
                         b.inputSigmas.at<double>(i), effect(i), b.outputUnit.c_str());
    }
    os << "\n";
}

}  // namespace su_tool
