// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The same test sources build two ways: against OpenCV's opencv_ts (inside an OpenCV source build with
// this module in OPENCV_EXTRA_MODULES_PATH) and against plain GoogleTest (the standalone build, which
// defines STEREO_UNCERTAINTY_STANDALONE; Debian ships no opencv_ts). Only plain GoogleTest macros are used.
#ifndef OPENCV_STEREO_UNCERTAINTY_TEST_PRECOMP_HPP
#define OPENCV_STEREO_UNCERTAINTY_TEST_PRECOMP_HPP

#ifdef STEREO_UNCERTAINTY_STANDALONE
#include <gtest/gtest.h>
#include "opencv2/core.hpp"
namespace opencv_test {
using namespace cv;
// opencv_ts (ts.hpp) hides these names inside opencv_test, so that tests say which one they mean (cv::norm or
// cvtest::norm): an unqualified call does not compile in the contrib build. The same guard here makes the
// standalone build fail the same way. Write cv::norm(...), cv::compare(...), etc.
#define SU_TEST_GUARD_SYMBOL(name) \
    class required_namespace_specificatin_here_for_symbol_##name {}; \
    using name = required_namespace_specificatin_here_for_symbol_##name;
SU_TEST_GUARD_SYMBOL(norm)
SU_TEST_GUARD_SYMBOL(add)
SU_TEST_GUARD_SYMBOL(multiply)
SU_TEST_GUARD_SYMBOL(divide)
SU_TEST_GUARD_SYMBOL(transpose)
SU_TEST_GUARD_SYMBOL(copyMakeBorder)
SU_TEST_GUARD_SYMBOL(filter2D)
SU_TEST_GUARD_SYMBOL(compare)
SU_TEST_GUARD_SYMBOL(minMaxIdx)
SU_TEST_GUARD_SYMBOL(threshold)
#undef SU_TEST_GUARD_SYMBOL
}
#else
#include "opencv2/ts.hpp"
#endif

#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "opencv2/calib3d.hpp"
#include "opencv2/stereo_uncertainty.hpp"

namespace opencv_test {
namespace su_test {

/** Central finite differences of f: R^n -> R^m at x (n x 1 CV_64F), as an m x n CV_64F matrix.
f(const Mat& x, Mat& y) fills y (m x 1 CV_64F) and returns false where f is not defined. The step of
component j is step * max(1, |x_j|); the truncation error of a central difference is O(step^2). */
template <class F>
cv::Mat numericJacobian(F f, const cv::Mat& x, double step = 1e-6)
{
    CV_Assert(x.type() == CV_64F && x.cols == 1);
    cv::Mat y0;
    CV_Assert(f(x, y0));
    cv::Mat J(y0.rows, x.rows, CV_64F);
    for (int j = 0; j < x.rows; ++j)
    {
        const double h = step * std::max(1.0, std::abs(x.at<double>(j)));
        cv::Mat xp = x.clone(), xm = x.clone(), yp, ym;
        xp.at<double>(j) += h;
        xm.at<double>(j) -= h;
        CV_Assert(f(xp, yp) && f(xm, ym));
        // Subtract first, then scale: a fused (yp - ym) / (2h) expression leaves eps |y| / h noise where f is flat.
        cv::Mat col = yp - ym;
        col /= 2 * h;
        col.copyTo(J.col(j));
    }
    return J;
}

/** Every entry of analytic within absTol + relTol * (largest |entry| of numeric's row) of numeric.
Scaling by the row keeps the check meaningful for rows of very different magnitude (pixels vs rays). */
inline ::testing::AssertionResult jacobianNear(const cv::Mat& analytic, const cv::Mat& numeric,
                                               double relTol, double absTol = 1e-12)
{
    if (analytic.size() != numeric.size())
        return ::testing::AssertionFailure() << "size " << analytic.size() << " vs " << numeric.size();
    for (int r = 0; r < analytic.rows; ++r)
    {
        double rowMax = 0;
        for (int c = 0; c < analytic.cols; ++c)
            rowMax = std::max(rowMax, std::abs(numeric.at<double>(r, c)));
        for (int c = 0; c < analytic.cols; ++c)
        {
            const double a = analytic.at<double>(r, c), n = numeric.at<double>(r, c);
            if (!(std::abs(a - n) <= absTol + relTol * rowMax))
                return ::testing::AssertionFailure() << "entry (" << r << "," << c << "): analytic " << a
                                                     << " numeric " << n << " (row max " << rowMax << ")";
        }
    }
    return ::testing::AssertionSuccess();
}

//! The true image points of world points X (M x 2N, one point per row, views in order): every view must see them.
inline cv::Mat imagePointsOf(const cv::stereo_uncertainty::ImageFormationModel& model, const std::vector<cv::Vec3d>& X)
{
    cv::Mat P((int)X.size(), 2 * model.numViews(), CV_64F);
    for (size_t j = 0; j < X.size(); ++j)
        for (int i = 0; i < model.numViews(); ++i)
        {
            cv::Vec2d q;
            CV_Assert(model.projectPoint(i, X[j], q) == cv::stereo_uncertainty::STATUS_OK);
            P.at<double>((int)j, 2 * i) = q[0];
            P.at<double>((int)j, 2 * i + 1) = q[1];
        }
    return P;
}

/** The true image points of world points X (M x 3 CV_64F, mm) in every view of a model: M x 2N CV_64F (u0, v0,
u1, v1, ...), as the design-stage experiments use them. Empty when a view does not see a point. */
inline cv::Mat imagePointsInEveryView(const cv::stereo_uncertainty::ImageFormationModel& model, const cv::Mat& X)
{
    const int N = model.numViews();
    cv::Mat P(X.rows, 2 * N, CV_64F);
    for (int j = 0; j < X.rows; ++j)
        for (int view = 0; view < N; ++view)
        {
            cv::Vec2d q;
            if (model.projectPoint(view, cv::Vec3d(X.ptr<double>(j)), q) != cv::stereo_uncertainty::STATUS_OK)
                return cv::Mat();
            P.at<double>(j, 2 * view) = q[0];
            P.at<double>(j, 2 * view + 1) = q[1];
        }
    return P;
}

/** A realistic calibration covariance Sigma_k of a two-view PinholeRigModel (the example): standard
deviations of 0.1% on the focal lengths, 0.5 px on the principal points, 1e-3 on k1, and 0.1 mrad on the
rotation and 0.1 mm on the translation of camera 2 (view 0's pose is the world frame); diagonal. */
inline cv::Mat rigCalibrationCov(const cv::stereo_uncertainty::ImageFormationModel& rig)
{
    const std::vector<cv::String> names = rig.paramNames();
    cv::Mat k;
    rig.getParams(k);
    cv::Mat cov = cv::Mat::zeros((int)names.size(), (int)names.size(), CV_64F);
    for (int i = 0; i < (int)names.size(); ++i)
    {
        const std::string name = names[i], field = name.substr(name.find('.') + 1);
        const bool second = name.compare(0, 6, "view1.") == 0;
        double sd = 0;
        if (field == "fx" || field == "fy") sd = 1e-3 * k.at<double>(i);
        else if (field == "cx" || field == "cy") sd = 0.5;
        else if (field == "k1") sd = 1e-3;
        else if (second && (field == "rx" || field == "ry" || field == "rz")) sd = 1e-4;
        else if (second && (field == "tx" || field == "ty" || field == "tz")) sd = 0.1;
        cov.at<double>(i, i) = sd * sd;
    }
    return cov;
}

//! Stacked image points (1 x 2N) of X in every view; asserts every view sees it.
inline cv::Mat imagePointsOf(const cv::stereo_uncertainty::ImageFormationModel& model, const cv::Vec3d& X)
{
    const cv::Mat p = imagePointsInEveryView(model, cv::Mat(cv::Matx13d(X[0], X[1], X[2])));
    CV_Assert(!p.empty());
    return p;
}

/** A file of the repository's samples/data: under $SU_DATA_DIR (set by ctest), else found from this header's
location (modules/stereo_uncertainty/test/). */
inline std::string dataPath(const std::string& name)
{
    const char* dir = std::getenv("SU_DATA_DIR");
    if (dir && *dir)
        return std::string(dir) + "/" + name;
    const std::string here = __FILE__;
    return here.substr(0, here.rfind("/modules/stereo_uncertainty/test/")) + "/samples/data/" + name;
}

/** The rig OpenCV's samples/cpp/stereo_calib.cpp calibrates on its own 13 chessboard pairs (opencv-doc's
left01..14.jpg, right01..14.jpg; CALIB_RATIONAL_MODEL with k3, k4, k5 fixed at 0), read from the two files it
wrote (samples/data/stereo_calib_{intrinsics,extrinsics}.yml). Lengths in chessboard squares. */
inline cv::Ptr<cv::stereo_uncertainty::PinholeRigModel> stereoCalibRig()
{
    const cv::stereo_uncertainty::Calibration c = cv::stereo_uncertainty::readCalibration(
        dataPath("stereo_calib_intrinsics.yml") + "," + dataPath("stereo_calib_extrinsics.yml"));
    return c.model.dynamicCast<cv::stereo_uncertainty::PinholeRigModel>();
}

/** f() throws a cv::Exception whose message contains `what` (the argument or entry it must name). */
template <class F>
::testing::AssertionResult throwsNaming(F f, const std::string& what)
{
    try
    {
        f();
    }
    catch (const cv::Exception& e)
    {
        if (e.err.find(what) != std::string::npos)
            return ::testing::AssertionSuccess();
        return ::testing::AssertionFailure() << "the message \"" << e.err << "\" does not name \"" << what << "\"";
    }
    return ::testing::AssertionFailure() << "no exception (expected one naming \"" << what << "\")";
}

}  // namespace su_test
}  // namespace opencv_test

#endif  // OPENCV_STEREO_UNCERTAINTY_TEST_PRECOMP_HPP
