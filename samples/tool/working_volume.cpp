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

std::vector<double> parseRangeOrList(const std::string& text, const std::string& what)
{
    std::vector<double> out;
    const std::vector<std::string> range = split(text, ':');
    if (range.size() == 3)
    {
        const double a = parseNumber(range[0], what), b = parseNumber(range[1], what), s = parseNumber(range[2], what);
        if (!(s > 0) || !(b >= a))
            throw UsageError(what + ": '" + text + "' must be start:stop:step with step > 0 and stop >= start");
        const long long n = (long long)std::floor((b - a) / s + 1e-9) + 1;
        if (n > 100000)
            throw UsageError(what + ": '" + text + "' has more than 10^5 values");
        for (long long i = 0; i < n; ++i)
            out.push_back(a + i * s);
        return out;
    }
    if (range.size() != 1)
        throw UsageError(what + ": '" + text + "' is neither start:stop:step nor a comma-separated list");
    for (const std::string& v : split(text, ','))
        out.push_back(parseNumber(v, what));
    return out;
}

}  // namespace su_tool
