// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "precomp.hpp"

#include "calibration_problem.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

namespace {

int numDist(const PinholeRigModel& rig, int view) { return (int)rig.distCoeffs(view).total(); }

//! Whether distortion coefficient j (OpenCV's order k1 k2 p1 p2 k3 k4 k5 k6 s1..s4 taux tauy) is estimated.
bool distortionFree(int j, int flags)
{
    if (flags & CALIB_FIX_INTRINSIC)
        return false;
    switch (j)
    {
    case 0: return !(flags & CALIB_FIX_K1);
    case 1: return !(flags & CALIB_FIX_K2);
    case 2:
    case 3: return !(flags & (CALIB_ZERO_TANGENT_DIST | CALIB_FIX_TANGENT_DIST));
    case 4: return !(flags & CALIB_FIX_K3);
    // As cv::calibrateCamera: k4..k6 only with CALIB_RATIONAL_MODEL, s1..s4 only with CALIB_THIN_PRISM_MODEL,
    // the tilt only with CALIB_TILTED_MODEL, whatever the length of the vector.
    case 5: return (flags & CALIB_RATIONAL_MODEL) && !(flags & CALIB_FIX_K4);
    case 6: return (flags & CALIB_RATIONAL_MODEL) && !(flags & CALIB_FIX_K5);
    case 7: return (flags & CALIB_RATIONAL_MODEL) && !(flags & CALIB_FIX_K6);
    case 8: case 9: case 10: case 11:
        return (flags & CALIB_THIN_PRISM_MODEL) && !(flags & CALIB_FIX_S1_S2_S3_S4);
    default:
        return (flags & CALIB_TILTED_MODEL) && !(flags & CALIB_FIX_TAUX_TAUY);
    }
}

}  // namespace

RigParameterization RigParameterization::fromFlags(const PinholeRigModel& start, int flags)
{
    CV_Assert(start.numViews() == 2);
    RigParameterization P;
    start.getParams(P.base);
    const int n = P.base.rows;
    P.thetaOf.assign(n, -1);
    P.coeff.assign(n, 0.);
    const double* k = P.base.ptr<double>();
    const auto addFree = [&](int i) {
        P.thetaOf[i] = P.numFree();
        P.coeff[i] = 1;
        P.freeIndex.push_back(i);
    };
    const auto tieTo = [&](int i, int like) {  // k_i is bound to the same free parameter, with the same factor, as k_like
        P.thetaOf[i] = P.thetaOf[like];
        P.coeff[i] = P.coeff[like];
    };
    const bool intrinsics = !(flags & CALIB_FIX_INTRINSIC);
    const int o0 = start.paramOffset(0);
    for (int v = 0; v < 2; ++v)
    {
        const int o = start.paramOffset(v), nd = numDist(start, v);
        if (intrinsics && !(flags & CALIB_FIX_FOCAL_LENGTH))
        {
            if (v == 1 && (flags & CALIB_SAME_FOCAL_LENGTH))
            {
                tieTo(o, o0);
                tieTo(o + 1, o0 + 1);
            }
            else
            {
                addFree(o + 1);  // fy
                if (flags & CALIB_FIX_ASPECT_RATIO)
                {
                    P.thetaOf[o] = P.thetaOf[o + 1];  // fx = (fx/fy of the start) * fy
                    P.coeff[o] = k[o] / k[o + 1];
                }
                else
                    addFree(o);
            }
        }
        if (intrinsics && !(flags & CALIB_FIX_PRINCIPAL_POINT))
        {
            addFree(o + 2);
            addFree(o + 3);
        }
        // o + 4, the skew: OpenCV's camera model has none; it stays as given (0).
        for (int j = 0; j < nd; ++j)
            if (distortionFree(j, flags))
                addFree(o + 5 + j);
        if (v == 1)  // view 0's pose is the world frame
            for (int j = 0; j < 6; ++j)
                addFree(o + 5 + nd + j);
    }
    return P;
}

RigParameterization RigParameterization::identity(const PinholeRigModel& rig)
{
    RigParameterization P;
    rig.getParams(P.base);
    for (int i = 0; i < P.base.rows; ++i)
    {
        P.thetaOf.push_back(i);
        P.coeff.push_back(1.);
        P.freeIndex.push_back(i);
    }
    return P;
}

Mat RigParameterization::toParams(const double* theta) const
{
    Mat k = base.clone();
    for (int i = 0; i < k.rows; ++i)
        if (thetaOf[i] >= 0)
            k.at<double>(i) = coeff[i] * theta[thetaOf[i]];
    return k;
}

void RigParameterization::fromParams(const Mat& k, double* theta) const
{
    for (int j = 0; j < numFree(); ++j)
        theta[j] = k.at<double>(freeIndex[j]);
}

Mat RigParameterization::jacobian() const
{
    Mat G = Mat::zeros(base.rows, numFree(), CV_64F);
    for (int i = 0; i < base.rows; ++i)
        if (thetaOf[i] >= 0)
            G.at<double>(i, thetaOf[i]) = coeff[i];
    return G;
}

StereoBundle::StereoBundle(const StereoObservations& obs, const PinholeRigModel& rig, const RigParameterization& param,
                           const std::vector<int>& views)
    : obs_(obs), param_(param), views_(views), numResiduals_(0)
{
    rig_ = rig.withParams(param.base).dynamicCast<PinholeRigModel>();
    CV_Assert(rig_ && rig_->numViews() == 2);
    for (int v : views_)
        for (int cam = 0; cam < 2; ++cam)
            for (int c = 0; c < obs_.numCorners(); ++c)
                numResiduals_ += obs_.isUsed(v, cam, c) ? 2 : 0;
}

Mat StereoBundle::pack(const PinholeRigModel& rig, const std::vector<Vec3d>& rvecs, const std::vector<Vec3d>& tvecs) const
{
    Mat theta(numParams(), 1, CV_64F), k;
    rig.getParams(k);
    param_.fromParams(k, theta.ptr<double>());
    double* pose = theta.ptr<double>() + param_.numFree();
    for (size_t a = 0; a < views_.size(); ++a)
        for (int j = 0; j < 3; ++j)
        {
            pose[6 * a + j] = rvecs[views_[a]][j];
            pose[6 * a + 3 + j] = tvecs[views_[a]][j];
        }
    return theta;
}

Ptr<PinholeRigModel> StereoBundle::unpack(const Mat& theta, std::vector<Vec3d>& rvecs, std::vector<Vec3d>& tvecs) const
{
    const double* th = theta.ptr<double>();
    const double* pose = th + param_.numFree();
    for (size_t a = 0; a < views_.size(); ++a)
    {
        rvecs[views_[a]] = Vec3d(pose[6 * a], pose[6 * a + 1], pose[6 * a + 2]);
        tvecs[views_[a]] = Vec3d(pose[6 * a + 3], pose[6 * a + 4], pose[6 * a + 5]);
    }
    return rig_->withParams(param_.toParams(th)).dynamicCast<PinholeRigModel>();
}

bool StereoBundle::evaluate(const Mat& theta, Mat& r, Mat* J) const
{
    CV_Assert(theta.type() == CV_64F && (int)theta.total() == numParams());
    const double* th = theta.ptr<double>();
    Ptr<ImageFormationModel> model;
    try
    {
        model = rig_->withParams(param_.toParams(th));
    }
    catch (const cv::Exception&)
    {
        return false;  // e.g. a trial step with a non-positive focal length
    }
    const int nf = param_.numFree(), np = model->numParams();
    r.create(numResiduals_, 1, CV_64F);
    if (J)
    {
        J->create(numResiduals_, numParams(), CV_64F);
        J->setTo(0);
    }
    std::vector<double> dk(J ? 2 * np : 0);
    int offset[2], length[2];
    for (int cam = 0; cam < 2; ++cam)
    {
        offset[cam] = rig_->paramOffset(cam);
        length[cam] = 11 + numDist(*rig_, cam);
    }
    int row = 0;
    for (size_t a = 0; a < views_.size(); ++a)
    {
        const int v = views_[a];
        const double* pose = th + nf + 6 * a;
        const Vec3d rvec(pose[0], pose[1], pose[2]), tvec(pose[3], pose[4], pose[5]);
        Mat Rm, dRm;
        Rodrigues(rvec, Rm, dRm);  // dRm: 3 x 9, row j = d(R row-major)/d(rvec_j)
        const Matx33d Rb(Rm);
        Matx33d dR[3];
        for (int j = 0; j < 3; ++j)
            dR[j] = Matx33d(dRm.ptr<double>(j));
        for (int cam = 0; cam < 2; ++cam)
            for (int c = 0; c < obs_.numCorners(); ++c)
            {
                if (!obs_.isUsed(v, cam, c))
                    continue;
                const Vec3d& X = obs_.objectPoints[v][c];
                const Vec3d X1 = Rb * X + tvec;  // camera 1's frame = the rig's world frame
                Vec2d q;
                Matx23d dX;
                if (model->projectPoint(cam, X1, q, J ? &dX : 0, J ? dk.data() : 0) != STATUS_OK)
                    return false;
                const Vec2d& m = obs_.image[cam][v][c];
                r.at<double>(row) = q[0] - m[0];
                r.at<double>(row + 1) = q[1] - m[1];
                if (J)
                {
                    double* J0 = J->ptr<double>(row);
                    double* J1 = J->ptr<double>(row + 1);
                    for (int i = offset[cam]; i < offset[cam] + length[cam]; ++i)
                    {
                        const int j = param_.thetaOf[i];
                        if (j < 0)
                            continue;
                        J0[j] += param_.coeff[i] * dk[i];
                        J1[j] += param_.coeff[i] * dk[np + i];
                    }
                    for (int j = 0; j < 3; ++j)
                    {
                        const Vec3d d = dR[j] * X;
                        J0[nf + 6 * a + j] = dX(0, 0) * d[0] + dX(0, 1) * d[1] + dX(0, 2) * d[2];
                        J1[nf + 6 * a + j] = dX(1, 0) * d[0] + dX(1, 1) * d[1] + dX(1, 2) * d[2];
                        J0[nf + 6 * a + 3 + j] = dX(0, j);
                        J1[nf + 6 * a + 3 + j] = dX(1, j);
                    }
                }
                row += 2;
            }
    }
    return true;
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv
