// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// What every ImageFormationModel shares: status names and the batch wrappers around the per-point core.
#include "precomp.hpp"
#include "array_utils.hpp"

namespace cv {
namespace stereo_uncertainty {

String statusName(int status)
{
    switch (status)
    {
    case STATUS_OK: return "ok";
    case STATUS_BEHIND_VIEW: return "behind_view";
    case STATUS_OUTSIDE_IMAGE: return "outside_image";
    case STATUS_NO_CONVERGENCE: return "no_convergence";
    case STATUS_TOTAL_INTERNAL_REFLECTION: return "total_internal_reflection";
    case STATUS_MISSED_SURFACE: return "missed_surface";
    case STATUS_WRONG_CHANNEL: return "wrong_channel";
    case STATUS_PARALLEL_RAYS: return "parallel_rays";
    case STATUS_INVALID_INPUT: return "invalid_input";
    case STATUS_DISTORTION_FOLD: return "distortion_fold";
    case STATUS_NEGATIVE_VARIANCE: return "negative_variance";
    case STATUS_INVALID_CALIBRATION: return "invalid_calibration";
    case STATUS_ILL_CONDITIONED: return "ill_conditioned";
    default: return "unknown";
    }
}

void ImageFormationModel::project(int view, InputArray worldPoints, OutputArray imagePoints,
                                  OutputArray status, OutputArray dPoint, OutputArray dParams) const
{
    CV_CheckGE(view, 0, "view must be a valid view index");
    CV_CheckLT(view, numViews(), "view must be a valid view index");
    const Mat X = detail::toPointMatrix(worldPoints, 3, "worldPoints");
    const int n = X.rows, np = numParams();
    imagePoints.create(n, 2, CV_64F);
    Mat P = imagePoints.getMat();
    Mat S, JX, JK;
    if (status.needed()) { status.create(n, 1, CV_32S); S = status.getMat(); }
    if (dPoint.needed()) { dPoint.create(2 * n, 3, CV_64F); JX = dPoint.getMat(); JX.setTo(0); }
    if (dParams.needed()) { dParams.create(2 * n, np, CV_64F); JK = dParams.getMat(); JK.setTo(0); }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    parallel_for_(Range(0, n), [&](const Range& r) {
        std::vector<double> jk(JK.empty() ? 0 : 2 * np);
        for (int i = r.start; i < r.end; ++i)
        {
            const Vec3d x(X.at<double>(i, 0), X.at<double>(i, 1), X.at<double>(i, 2));
            Vec2d p;
            Matx23d jx;
            int st = STATUS_INVALID_INPUT;
            if (std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]))
                st = projectPoint(view, x, p, JX.empty() ? 0 : &jx, JK.empty() ? 0 : jk.data());
            if (st == STATUS_OK && !isInImage(view, Point2d(p[0], p[1])))
                st = STATUS_OUTSIDE_IMAGE;
            const bool valid = st == STATUS_OK || st == STATUS_OUTSIDE_IMAGE;
            P.at<double>(i, 0) = valid ? p[0] : nan;
            P.at<double>(i, 1) = valid ? p[1] : nan;
            if (!S.empty()) S.at<int>(i) = st;
            if (!JX.empty())
                for (int a = 0; a < 2; ++a)
                    for (int b = 0; b < 3; ++b)
                        JX.at<double>(2 * i + a, b) = valid ? jx(a, b) : nan;
            if (!JK.empty())
                for (int a = 0; a < 2; ++a)
                    for (int b = 0; b < np; ++b)
                        JK.at<double>(2 * i + a, b) = valid ? jk[a * np + b] : nan;
        }
    });
}

void ImageFormationModel::backproject(int view, InputArray imagePoints, OutputArray rayOrigins,
                                      OutputArray rayDirections, OutputArray status, OutputArray dImage,
                                      OutputArray dParams) const
{
    CV_CheckGE(view, 0, "view must be a valid view index");
    CV_CheckLT(view, numViews(), "view must be a valid view index");
    const Mat U = detail::toPointMatrix(imagePoints, 2, "imagePoints");
    const int n = U.rows, np = numParams();
    rayOrigins.create(n, 3, CV_64F);
    rayDirections.create(n, 3, CV_64F);
    Mat C = rayOrigins.getMat(), V = rayDirections.getMat();
    Mat S, JU, JK;
    if (status.needed()) { status.create(n, 1, CV_32S); S = status.getMat(); }
    if (dImage.needed()) { dImage.create(6 * n, 2, CV_64F); JU = dImage.getMat(); }
    if (dParams.needed()) { dParams.create(6 * n, np, CV_64F); JK = dParams.getMat(); }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    parallel_for_(Range(0, n), [&](const Range& r) {
        std::vector<double> jk(JK.empty() ? 0 : 6 * np);
        for (int i = r.start; i < r.end; ++i)
        {
            const Vec2d p(U.at<double>(i, 0), U.at<double>(i, 1));
            Ray ray;
            Matx<double, 6, 2> ju;
            int st = STATUS_INVALID_INPUT;
            if (std::isfinite(p[0]) && std::isfinite(p[1]))
                st = backprojectPoint(view, p, ray, JU.empty() ? 0 : &ju, JK.empty() ? 0 : jk.data());
            const bool valid = st == STATUS_OK;
            for (int a = 0; a < 3; ++a)
            {
                C.at<double>(i, a) = valid ? ray.c[a] : nan;
                V.at<double>(i, a) = valid ? ray.v[a] : nan;
            }
            if (!S.empty()) S.at<int>(i) = st;
            if (!JU.empty())
                for (int a = 0; a < 6; ++a)
                    for (int b = 0; b < 2; ++b)
                        JU.at<double>(6 * i + a, b) = valid ? ju(a, b) : nan;
            if (!JK.empty())
                for (int a = 0; a < 6; ++a)
                    for (int b = 0; b < np; ++b)
                        JK.at<double>(6 * i + a, b) = valid ? jk[a * np + b] : nan;
        }
    });
}

}  // namespace stereo_uncertainty
}  // namespace cv
