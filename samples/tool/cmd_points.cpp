// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// `project` and `triangulate`: point tables through the model, one output row per input row.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "commands.hpp"
#include "errors_options.hpp"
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
    const Calibration c = readCalibration(source);
    // OpenCV's stereo_calib.cpp writes no image size: then no pixel is ever outside the image. Say so.
    for (int i = 0; i < c.model->numViews(); ++i)
        if (c.model->imageSize(i).empty())
        {
            std::cerr << "stereo_uncertainty: warning: " << source << " gives no image size for view " << i + 1
                      << ": outside_image is never reported (add image_width and image_height)" << std::endl;
            break;
        }
    return c;
}

std::string lengthUnit(const Calibration& calib)
{
    return calib.unit.empty() ? std::string("the calibration's unit") : calib.unit;
}

std::string measurementUnit(const cv::stereo_uncertainty::Measurement& m, const Calibration& calib, bool inFile)
{
    // Measurement::unit() states lengths in mm ("mm", "mm^2"); the calibration's lengths may be squares.
    const std::string u = m.unit();
    const size_t at = u.find("mm");
    if (at == std::string::npos || calib.unit == "mm")
        return u;
    std::string len = calib.unit;
    if (len.empty())  // no apostrophe in files: OpenCV's JSON writer escapes it as \', which is not JSON
        len = inFile ? "calibration_unit" : at + 2 == u.size() ? "the calibration's unit" : "(the calibration's unit)";
    return u.substr(0, at) + len + u.substr(at + 2);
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
    Options opts("project", "Projects world points (CSV columns x,y,z in the calibration's length unit, world frame) into every view; writes "
                            "u1,v1,...,uN,vN (px) and a status per point (outside_image keeps the pixels).",
                 {{"calib", "C", "paper-rig", false, kCalibHelp},
                  {"points", "IN.csv", "", true, "input points, CSV with header x,y,z"},
                  {"output", "OUT", "", true, "output table: .csv, .yml, .json or .xml"}});
    if (!opts.parse(argc, argv, 2))
        return 0;
    const std::string out = opts.str("output");
    outputFormat(out, "project");  // reject an unknown extension before doing any work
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
    std::vector<OptionSpec> specs = {
        {"calib", "C", "paper-rig", false, kCalibHelp},
        {"points", "IN.csv", "", true, "input image points, CSV with header u1,v1,...,uN,vN (px)"},
        {"output", "OUT", "", true, "output table: .csv, .yml, .json or .xml"},
        {"cost", "NAME", "default", false, "default (the model's), reprojection (eq. 4) or ray-distance (eq. 6)"},
        {"method", "M", "linear", false, "method of the covariance columns: linear, unscented or montecarlo"}};
    for (const OptionSpec& s : errorOptionSpecs())
        specs.push_back(s);
    Options opts("triangulate",
                 "Triangulates image points (CSV columns u1,v1,...,uN,vN in px) by minimizing the chosen cost; "
                 "writes x,y,z (world frame, the calibration's length unit: mm for the built-ins), the covariance of each point (cxx,cxy,cxz,cyy,cyz,czz, its square, by "
                 "--method, for the image error --sigma-p and optionally the calibration error --calib-cov) and a "
                 "status per point.",
                 specs);
    if (!opts.parse(argc, argv, 2))
        return 0;
    const std::string out = opts.str("output");
    outputFormat(out, "triangulate");
    const std::string costName = opts.str("cost");
    Triangulator::Params params;
    if (costName == "default") params.cost = COST_DEFAULT;
    else if (costName == "reprojection") params.cost = COST_REPROJECTION;
    else if (costName == "ray-distance") params.cost = COST_RAY_DISTANCE;
    else throw UsageError("--cost: '" + costName + "' is not one of default, reprojection, ray-distance");
    const std::vector<std::string> methods = methodList(opts, {"linear", "unscented", "montecarlo"});
    if (methods.size() != 1)
        throw UsageError("--method: triangulate writes one covariance per point: give one method");
    const Calibration calib = loadCalibration(opts.str("calib"));
    const InputErrors errors = inputErrors(opts, calib);
    if (!opts.has("sigma-p") && !opts.has("image-cov") && calib.imagePointCovariance.empty())
        std::cerr << "stereo_uncertainty triangulate: note: no --sigma-p, --image-cov or image_point_covariance in the "
                     "calibration: the covariance columns are for sigma_p = 1 px" << std::endl;
    const cv::Ptr<ErrorPropagator> prop = makePropagator(methods[0], opts);
    const int n = calib.model->numViews();
    const Table in = readCsvTable(opts.str("points"), imageColumns(n));
    cv::Mat P((int)in.rows.size(), 2 * n, CV_64F);
    for (int r = 0; r < P.rows; ++r)
        std::copy(in.rows[r].begin(), in.rows[r].end(), P.ptr<double>(r));
    const cv::Ptr<Triangulator> tri = Triangulator::create(calib.model, errors.imagePointCov, params);
    cv::Mat X, S, means, covs, covStatus;
    tri->triangulate(P, X, S);
    withProgress(methods[0], [&] { prop->propagateBatch(tri, P, errors, means, covs, cv::noArray(), covStatus); });
    std::vector<std::vector<double>> rows(P.rows, std::vector<double>(9));
    std::vector<std::string> status(P.rows);
    const int upper[6] = {0, 1, 2, 4, 5, 8};  // xx, xy, xz, yy, yz, zz of the row-major 3x3
    for (int r = 0; r < P.rows; ++r)
    {
        for (int a = 0; a < 3; ++a)
            rows[r][a] = X.at<double>(r, a);
        for (int c = 0; c < 6; ++c)
            rows[r][3 + c] = covs.at<double>(r, upper[c]);
        const int st = S.at<int>(r) != STATUS_OK ? S.at<int>(r) : covStatus.at<int>(r);
        status[r] = statusName(st);
    }
    writeTable(out, "points", {"x", "y", "z", "cxx", "cxy", "cxz", "cyy", "cyz", "czz"}, rows, status);
    return 0;
}

}  // namespace su_tool
