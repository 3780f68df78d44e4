// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// `project` and `triangulate`: point tables through the model, one output row per input row.
#include <algorithm>
#include <cmath>
#include <limits>

#include "commands.hpp"
#include "options.hpp"
#include "table_io.hpp"

namespace su_tool {

using namespace cv::stereo_uncertainty;

const char* const kCalibHelp =
    "calibration: a built-in name (paper-rig, paper-endoscope), a module calibration file (.yml/.json/.xml), "
    "OpenCV's stereo_calib pair as intrinsics.yml,extrinsics.yml, or a single-camera calibration file";

Calibration loadCalibration(const std::string& source)
{
    if (source.empty())
        throw UsageError("--calib: empty value");
    return readCalibration(source);
}

//! Column names u1,v1,...,uN,vN (views counted from 1 in files, as users count them).
static std::vector<std::string> imageColumns(int numViews)
{
    std::vector<std::string> cols;
    for (int i = 1; i <= numViews; ++i)
    {
        cols.push_back("u" + std::to_string(i));
        cols.push_back("v" + std::to_string(i));
    }
    return cols;
}

int cmdProject(int argc, char** argv)
{
    Options opts("project", "Projects world points (CSV columns x,y,z in mm, world frame) into every view; writes "
                            "u1,v1,...,uN,vN (px) and a status per point (outside_image keeps the pixels).",
                 {{"calib", "C", "paper-rig", false, kCalibHelp},
                  {"points", "IN.csv", "", true, "input points, CSV with header x,y,z (mm)"},
                  {"output", "OUT", "", true, "output table: .csv, .yml, .json or .xml"}});
    if (!opts.parse(argc, argv, 2))
        return 0;
    const std::string out = opts.str("output");
    outputFormat(out);  // reject an unknown extension before doing any work
    const Calibration calib = loadCalibration(opts.str("calib"));
    const ImageFormationModel& model = *calib.model;
    const Table in = readCsvTable(opts.str("points"), {"x", "y", "z"});
    const int n = model.numViews();
    std::vector<std::vector<double>> rows(in.rows.size(), std::vector<double>(2 * n));
    std::vector<std::string> status(in.rows.size());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (size_t r = 0; r < in.rows.size(); ++r)
    {
        const cv::Vec3d X(in.rows[r][0], in.rows[r][1], in.rows[r][2]);
        int worst = STATUS_OK;
        for (int i = 0; i < n; ++i)
        {
            cv::Vec2d p;
            int st = model.projectPoint(i, X, p);
            if (st == STATUS_OK && !model.isInImage(i, cv::Point2d(p[0], p[1])))
                st = STATUS_OUTSIDE_IMAGE;
            const bool valid = st == STATUS_OK || st == STATUS_OUTSIDE_IMAGE;
            rows[r][2 * i] = valid ? p[0] : nan;
            rows[r][2 * i + 1] = valid ? p[1] : nan;
            // The row's status is the first hard failure, else outside_image if any view has it.
            if (worst == STATUS_OK || (worst == STATUS_OUTSIDE_IMAGE && !valid))
                worst = st;
        }
        status[r] = statusName(worst);
    }
    writeTable(out, "points", imageColumns(n), rows, status);
    return 0;
}

int cmdTriangulate(int argc, char** argv)
{
    Options opts("triangulate",
                 "Triangulates image points (CSV columns u1,v1,...,uN,vN in px) by minimizing the chosen cost; "
                 "writes x,y,z (mm, world frame) and a status per point.",
                 {{"calib", "C", "paper-rig", false, kCalibHelp},
                  {"points", "IN.csv", "", true, "input image points, CSV with header u1,v1,...,uN,vN (px)"},
                  {"output", "OUT", "", true, "output table: .csv, .yml, .json or .xml"},
                  {"sigma-p", "S", "", false,
                   "image point error sigma_p (px) for the cost's weights; default: the calibration file's, else 1"},
                  {"cost", "NAME", "default", false,
                   "default (the model's), reprojection (eq. 4) or ray-distance (eq. 6)"}});
    if (!opts.parse(argc, argv, 2))
        return 0;
    const std::string out = opts.str("output");
    outputFormat(out);
    const std::string costName = opts.str("cost");
    Triangulator::Params params;
    if (costName == "default") params.cost = COST_DEFAULT;
    else if (costName == "reprojection") params.cost = COST_REPROJECTION;
    else if (costName == "ray-distance") params.cost = COST_RAY_DISTANCE;
    else throw UsageError("--cost: '" + costName + "' is not one of default, reprojection, ray-distance");
    cv::Mat cov;
    if (opts.has("sigma-p"))
    {
        const double s = opts.number("sigma-p");
        if (!(s > 0))
            throw UsageError("--sigma-p: must be positive, got " + opts.str("sigma-p"));
        cov = cv::Mat(1, 1, CV_64F, cv::Scalar(s * s));
    }
    const Calibration calib = loadCalibration(opts.str("calib"));
    if (cov.empty())
        cov = calib.imagePointCovariance;
    const int n = calib.model->numViews();
    const Table in = readCsvTable(opts.str("points"), imageColumns(n));
    cv::Mat P((int)in.rows.size(), 2 * n, CV_64F);
    for (int r = 0; r < P.rows; ++r)
        std::copy(in.rows[r].begin(), in.rows[r].end(), P.ptr<double>(r));
    cv::Mat X, S;
    Triangulator::create(calib.model, cov, params)->triangulate(P, X, S);
    std::vector<std::vector<double>> rows(P.rows, std::vector<double>(3));
    std::vector<std::string> status(P.rows);
    for (int r = 0; r < P.rows; ++r)
    {
        for (int a = 0; a < 3; ++a)
            rows[r][a] = X.at<double>(r, a);
        status[r] = statusName(S.at<int>(r));
    }
    writeTable(out, "points", {"x", "y", "z"}, rows, status);
    return 0;
}

}  // namespace su_tool
