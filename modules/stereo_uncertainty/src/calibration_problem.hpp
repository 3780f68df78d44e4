// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The bundle adjustment of calibrateStereoRig(): its data, its free parameters (what the CALIB_* flags leave
// free, and how they tie rig parameters together), and the reprojection residuals with their analytic Jacobian.
#ifndef OPENCV_STEREO_UNCERTAINTY_CALIBRATION_PROBLEM_HPP
#define OPENCV_STEREO_UNCERTAINTY_CALIBRATION_PROBLEM_HPP

#include <vector>

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty/models.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

//! The corners of every view: the board's points (board frame) and their images in both cameras.
struct StereoObservations
{
    int numViews() const { return (int)objectPoints.size(); }
    int numCorners() const { return objectPoints.empty() ? 0 : (int)objectPoints[0].size(); }
    bool isUsed(int view, int camera, int corner) const { return used.at<uchar>(view, camera * numCorners() + corner) != 0; }

    std::vector<std::vector<Vec3d>> objectPoints;  //!< [view][corner], board frame
    std::vector<std::vector<Vec2d>> image[2];      //!< [camera][view][corner], px
    Mat used;                                      //!< views x (2 * corners) CV_8U: 1 where the observation is used
};

/** The free parameters theta of the rig: k = base + G theta, where each entry of k is either fixed (its base
value) or c * theta_j for one free parameter j (c = 1, or the fixed aspect ratio fx/fy). */
struct RigParameterization
{
    /** From the flags (cv::CALIB_*) and the start rig: which entries of k are free or tied. View 0's pose and
    the skews are always fixed. */
    static RigParameterization fromFlags(const PinholeRigModel& start, int flags);
    //! Every entry of k free (theta = k): the Jacobian of the full parameter vector.
    static RigParameterization identity(const PinholeRigModel& rig);

    int numFree() const { return (int)freeIndex.size(); }
    Mat toParams(const double* theta) const;   //!< k (numParams x 1) of theta
    void fromParams(const Mat& k, double* theta) const;  //!< theta of a k that respects the ties
    Mat jacobian() const;                      //!< G, numParams x numFree

    Mat base;                   //!< numParams x 1: the values of the fixed entries
    std::vector<int> thetaOf;   //!< per entry of k: its free parameter, or -1 when fixed
    std::vector<double> coeff;  //!< per entry of k: c in k_i = c * theta_j
    std::vector<int> freeIndex; //!< per free parameter: the entry of k it is (the one with c = 1)
};

/** The bundle adjustment restricted to a set of views (all of them, or all but one for the jackknife).
Parameters: theta = (free rig parameters, then per active view rx ry rz tx ty tz of its board pose in camera 1).
Residuals: per active view, the used observations of camera 1 in corner order, then those of camera 2, each
(u - u_observed, v - v_observed), px. */
class StereoBundle
{
public:
    StereoBundle(const StereoObservations& obs, const PinholeRigModel& rig, const RigParameterization& param,
                 const std::vector<int>& views);

    int numParams() const { return param_.numFree() + 6 * (int)views_.size(); }
    int numResiduals() const { return numResiduals_; }
    const std::vector<int>& views() const { return views_; }
    const RigParameterization& parameterization() const { return param_; }

    //! theta from the rig and the board poses (indexed by view of the observations).
    Mat pack(const PinholeRigModel& rig, const std::vector<Vec3d>& rvecs, const std::vector<Vec3d>& tvecs) const;
    //! The rig and the board poses of the active views of theta (the other views' poses are left as they are).
    Ptr<PinholeRigModel> unpack(const Mat& theta, std::vector<Vec3d>& rvecs, std::vector<Vec3d>& tvecs) const;

    /** Residuals r (numResiduals x 1) and, if J is not null, dr/dtheta (numResiduals x numParams). False when
    theta is not a valid rig (e.g. a non-positive focal length) or a point is behind a camera. */
    bool evaluate(const Mat& theta, Mat& r, Mat* J) const;

private:
    const StereoObservations& obs_;
    Ptr<PinholeRigModel> rig_;
    RigParameterization param_;
    std::vector<int> views_;
    int numResiduals_;
};

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv

#endif  // OPENCV_STEREO_UNCERTAINTY_CALIBRATION_PROBLEM_HPP
