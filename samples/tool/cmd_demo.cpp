// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// `demo`: the main job. On a built-in system, project points of the working volume, add Gaussian image
// noise, triangulate every noisy observation, and print the error of the 3D points (bias and sigma per axis).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "commands.hpp"
#include "options.hpp"
#include "working_volume.hpp"

namespace su_tool {

using namespace cv::stereo_uncertainty;

int cmdDemo(int argc, char** argv)
{
    Options opts("demo", "Projects points of the working volume, adds image noise, triangulates and prints the "
                         "error of the triangulated points.",
                 {{"calib", "C", "paper-rig", false, kCalibHelp},
                  {"sigma-p", "S", "1", false, "image noise sigma_p, px"},
                  {"trials", "N", "2000", false, "noisy observations per point"},
                  {"seed", "K", "2018", false, "random seed"},
                  {"z", "LIST", "", false,
                   "depths, in the calibration's length unit (default: 5, 10 and 15 baselines for a rig, 10, 25, 40 "
                   "for an endoscope)"}});
    if (!opts.parse(argc, argv, 2))
        return 0;
    const double sigma = opts.number("sigma-p");
    const long long trials = opts.integer("trials");
    if (!(sigma > 0))
        throw UsageError("--sigma-p: must be positive");
    if (trials < 2 || trials > 10000000)
        throw UsageError("--trials: must be between 2 and 10^7");
    const Calibration calib = loadCalibration(opts.str("calib"));
    const ImageFormationModel& model = *calib.model;
    const int n = model.numViews();

    // Points at the centre and near the edge (80% of the half-width) of the common field, over the working
    // range of the calibration (its unit: a stereo_calib rig is in chessboard squares) or --z.
    const std::vector<double> zs = opts.has("z") && !opts.str("z").empty() ? parseRangeOrList(opts.str("z"), "--z")
                                                                           : workingDepths(model);
    std::cout << "stereo_uncertainty demo: " << opts.str("calib") << ", sigma_p = " << sigma << " px, " << trials
              << " noisy observations per point, seed " << opts.str("seed") << "\n\n";
    std::cout << cv::format("%-28s %-9s %10s %10s %10s   %9s %9s %9s\n", "true point", "status", "bias x",
                            "bias y", "bias z", "sigma x", "sigma y", "sigma z");
    cv::RNG rng((uint64_t)opts.integer("seed"));
    const cv::Ptr<Triangulator> tri = Triangulator::create(calib.model, cv::Mat(1, 1, CV_64F, cv::Scalar(sigma * sigma)));
    for (double z : zs)
        for (double edge : {0.0, 0.8})
        {
            double xmin, xmax;
            if (!commonFieldAtDepth(model, z, 0.0, xmin, xmax))
            {
                std::cout << cv::format("z = %-24g no point at this depth is seen by every view\n", z);
                break;
            }
            const cv::Vec3d X(0.5 * (xmin + xmax) + edge * 0.5 * (xmax - xmin), 0, z);
            cv::Mat clean(1, 2 * n, CV_64F);
            int st = STATUS_OK;
            for (int i = 0; i < n && st == STATUS_OK; ++i)
            {
                cv::Vec2d p;
                st = model.projectPoint(i, X, p);
                if (st == STATUS_OK && !model.isInImage(i, cv::Point2d(p[0], p[1])))
                    st = STATUS_OUTSIDE_IMAGE;
                clean.at<double>(2 * i) = p[0];
                clean.at<double>(2 * i + 1) = p[1];
            }
            const std::string label = cv::format("(%.1f, %.1f, %.1f)", X[0], X[1], X[2]);
            if (st != STATUS_OK)
            {
                std::cout << cv::format("%-28s %-9s\n", label.c_str(), statusName(st).c_str());
                continue;
            }
            cv::Mat noisy = cv::repeat(clean, (int)trials, 1), noise(noisy.size(), CV_64F);
            rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
            noisy += noise;
            cv::Mat Xh, S;
            tri->triangulate(noisy, Xh, S);
            cv::Vec3d sum(0, 0, 0), sq(0, 0, 0);
            int ok = 0;
            for (int t = 0; t < Xh.rows; ++t)
            {
                if (S.at<int>(t) != STATUS_OK)
                    continue;
                ++ok;
                for (int a = 0; a < 3; ++a)
                {
                    const double e = Xh.at<double>(t, a) - X[a];
                    sum[a] += e;
                    sq[a] += e * e;
                }
            }
            cv::Vec3d bias = sum / ok, sd;
            for (int a = 0; a < 3; ++a)
                sd[a] = std::sqrt(std::max(0.0, (sq[a] - ok * bias[a] * bias[a]) / (ok - 1)));
            std::cout << cv::format("%-28s %-9s %10.4g %10.4g %10.4g   %9.4g %9.4g %9.4g", label.c_str(),
                                    ok == Xh.rows ? "ok" : cv::format("%d fail", Xh.rows - ok).c_str(), bias[0],
                                    bias[1], bias[2], sd[0], sd[1], sd[2])
                      << "\n";
        }
    std::cout << "\nbias = mean(x^ - x), sigma = standard deviation of x^, both in " << lengthUnit(calib)
              << ", from the noisy trials.\n";
    return 0;
}

}  // namespace su_tool
