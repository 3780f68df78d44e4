// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// How accurate is my stereo rig? Reads the files OpenCV's samples/cpp/stereo_calib.cpp writes and prints the
// predicted standard deviation of a triangulated point on the axis at several depths.
//   stereo_calib_uncertainty --intrinsics=intrinsics.yml --extrinsics=extrinsics.yml --sigma-p=0.5
#include <iostream>

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty.hpp"

using namespace cv;
namespace su = cv::stereo_uncertainty;

int main(int argc, char** argv)
{
    const CommandLineParser parser(argc, argv,
                                   "{intrinsics | | stereo_calib intrinsics.yml (M1 D1 M2 D2)}"
                                   "{extrinsics | | stereo_calib extrinsics.yml (R T)}"
                                   "{sigma-p    | 0.5 | image point error, px}"
                                   "{help h     | | print this help}");
    if (parser.has("help") || !parser.has("intrinsics") || !parser.has("extrinsics"))
    {
        parser.printMessage();
        return parser.has("help") ? 0 : 2;
    }
    try
    {
        // 1. The rig, as stereo_calib.cpp calibrated it (world frame = camera 1; lengths in the unit of the
        //    calibration target's square size).
        const su::Calibration calib =
            su::readCalibration(parser.get<String>("intrinsics") + "," + parser.get<String>("extrinsics"));
        // 2. The image error: sigma_p px on every coordinate of both images.
        const double sigmaP = parser.get<double>("sigma-p");
        su::InputErrors errors;
        errors.imagePointCov = Mat(1, 1, CV_64F, Scalar(sigmaP * sigmaP));
        // 3. Optimal triangulation (reprojection error, eq. 4) and the unscented transform (eq. 12-13).
        const Ptr<su::Triangulator> tri = su::Triangulator::create(calib.model, errors.imagePointCov);
        const Ptr<su::ErrorPropagator> ut = su::UnscentedPropagator::create();
        // 4. Depths of 2.5 to 20 baselines (the calibration's unit: stereo_calib.cpp's are chessboard squares).
        const Ptr<su::PinholeRigModel> rig = calib.model.dynamicCast<su::PinholeRigModel>();
        Mat R, T;
        rig->getPose(1, R, T);
        const double baseline = norm(T);
        std::cout << "depth      sigma x    sigma y    sigma z  (the calibration's length unit)\n";
        for (double z = 2.5 * baseline; z <= 20.01 * baseline; z *= 2)
        {
            // 5. Project the true point into both images, then predict the error of its estimate.
            Mat p(1, 4, CV_64F);
            for (int view = 0; view < 2; ++view)
            {
                Vec2d q;
                if (calib.model->projectPoint(view, Vec3d(0, 0, z), q) != su::STATUS_OK)
                    return std::cerr << "the point at z = " << z << " is behind a camera\n", 1;
                p.at<double>(2 * view) = q[0];
                p.at<double>(2 * view + 1) = q[1];
            }
            const su::PointUncertainty u = ut->propagatePoint(tri, p, errors);
            const Vec3d s = u.sigma();
            std::cout << format("%10.4g %10.4g %10.4g %10.4g\n", z, s[0], s[1], s[2]);
        }
    }
    catch (const cv::Exception& e)
    {
        std::cerr << e.err << "\n";
        return 2;
    }
    return 0;
}
