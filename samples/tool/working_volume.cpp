// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "working_volume.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "options.hpp"

namespace su_tool {

using namespace cv::stereo_uncertainty;

bool commonFieldAtDepth(const ImageFormationModel& model, double z, double y, double& xmin, double& xmax)
{
    xmin = std::numeric_limits<double>::infinity();
    xmax = -xmin;
    for (int i = -2000; i <= 2000; ++i)
    {
        const double x = i * std::abs(z) / 1000;
        bool seen = true;
        for (int v = 0; v < model.numViews() && seen; ++v)
        {
            cv::Vec2d p;
            seen = model.projectPoint(v, cv::Vec3d(x, y, z), p) == STATUS_OK && model.isInImage(v, cv::Point2d(p[0], p[1]));
        }
        if (seen)
        {
            xmin = std::min(xmin, x);
            xmax = std::max(xmax, x);
        }
    }
    return xmin <= xmax;
}

std::vector<double> workingDepths(const ImageFormationModel& model)
{
    const PinholeRigModel* rig = dynamic_cast<const PinholeRigModel*>(&model);
    if (!rig)
        return {10.0, 25.0, 40.0};
    std::vector<cv::Vec3d> centres;
    for (int v = 0; v < rig->numViews(); ++v)
    {
        cv::Matx33d R;
        cv::Vec3d t;
        rig->getPose(v, R, t);
        centres.push_back(-(R.t() * t));
    }
    double b = 0;
    for (size_t i = 0; i < centres.size(); ++i)
        for (size_t j = i + 1; j < centres.size(); ++j)
            b = std::max(b, cv::norm(centres[i] - centres[j]));
    return {5 * b, 10 * b, 15 * b};
}

std::vector<double> parseRangeOrList(const std::string& text, const std::string& what)
{
    std::vector<double> out;
    const std::vector<std::string> range = split(text, ':');
    if (range.size() == 3)
    {
        const double a = parseFiniteNumber(range[0], what), b = parseFiniteNumber(range[1], what),
                     s = parseFiniteNumber(range[2], what);
        if (!(s > 0) || !(b >= a))
            throw UsageError(what + ": '" + text + "' must be start:stop:step with step > 0 and stop >= start");
        // The count as a double first: (b - a) / s may overflow (0:1e300:1e-300), and converting an infinite or
        // too large double to an integer is undefined (found by the options fuzz target).
        const double count = std::floor((b - a) / s + 1e-9) + 1;
        if (!(count <= 100000))
            throw UsageError(what + ": '" + text + "' has more than 10^5 values");
        const long long n = (long long)count;
        for (long long i = 0; i < n; ++i)
            out.push_back(a + i * s);
        return out;
    }
    if (range.size() != 1)
        throw UsageError(what + ": '" + text + "' is neither start:stop:step nor a comma-separated list");
    for (const std::string& v : split(text, ','))
        out.push_back(parseFiniteNumber(v, what));
    return out;
}

}  // namespace su_tool
