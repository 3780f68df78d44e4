// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "precomp.hpp"

#include "opencv2/imgproc.hpp"

namespace cv {
namespace stereo_uncertainty {

namespace {

/** The sub-pixel half-window is this fraction of the smallest spacing of neighbouring corners: the window
then stays inside the four squares around the corner (a half-window of half the spacing would reach the
neighbouring corners), with a margin for the board's foreshortening across the window. */
const double kWindowFraction = 0.35;
const int kMinHalfWindow = 2, kMaxHalfWindow = 11;

}  // namespace

bool detectChessboardCorners(InputArray image, Size patternSize, OutputArray corners, int flags)
{
    if (image.empty())
        CV_Error(Error::StsBadArg, "image is empty");
    if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4))
        CV_Error(Error::StsBadArg, format("image must be 8-bit with 1, 3 or 4 channels, got depth %d with %d channels",
                                          image.depth(), image.channels()));
    if (patternSize.width < 2 || patternSize.height < 2)
        CV_Error(Error::StsBadArg, format("patternSize must be at least 2x2 inner corners, got %dx%d",
                                          patternSize.width, patternSize.height));
    Mat grey = image.getMat();
    if (grey.channels() == 3)
        cvtColor(grey, grey, COLOR_BGR2GRAY);
    else if (grey.channels() == 4)
        cvtColor(grey, grey, COLOR_BGRA2GRAY);
    std::vector<Point2f> found;
    if (!findChessboardCorners(grey, patternSize, found, CALIB_CB_ADAPTIVE_THRESH | CALIB_CB_NORMALIZE_IMAGE | flags) ||
        (int)found.size() != patternSize.area())
    {
        corners.release();
        return false;
    }
    double spacing = std::numeric_limits<double>::infinity();
    for (int y = 0; y < patternSize.height; ++y)
        for (int x = 0; x < patternSize.width; ++x)
        {
            const Point2f& p = found[y * patternSize.width + x];
            if (x + 1 < patternSize.width)
                spacing = std::min(spacing, (double)cv::norm(found[y * patternSize.width + x + 1] - p));
            if (y + 1 < patternSize.height)
                spacing = std::min(spacing, (double)cv::norm(found[(y + 1) * patternSize.width + x] - p));
        }
    const int w = std::max(kMinHalfWindow, std::min(kMaxHalfWindow, (int)std::floor(kWindowFraction * spacing)));
    cornerSubPix(grey, found, Size(w, w), Size(-1, -1), TermCriteria(TermCriteria::COUNT + TermCriteria::EPS, 40, 1e-3));
    Mat(found).copyTo(corners);
    return true;
}

}  // namespace stereo_uncertainty
}  // namespace cv
