// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The point experiment of Gorevoy et al. 2018 (section 3, Fig. 5-6) in miniature: the paper's two-camera rig,
// one point on the axis, sigma_p on every image coordinate, no calibration error. Prints the mean, bias and
// standard deviations of the triangulated point by linearization (eq. 8-10), the unscented transform (eq.
// 12-13) and Monte Carlo, and the semi-axes of the 0.9545 confidence ellipsoid.
//   pinhole_rig_point --z=2500 --sigma-p=1 --samples=100000
#include <iostream>

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty.hpp"

using namespace cv;
namespace su = cv::stereo_uncertainty;

int main(int argc, char** argv)
{
    const CommandLineParser parser(argc, argv,
                                   "{x          | 0      | true point x, mm}"
                                   "{y          | 0      | true point y, mm}"
                                   "{z          | 2500   | true point z (depth), mm; the rig works at 1000-3000}"
                                   "{sigma-p    | 1      | image noise, px}"
                                   "{samples    | 100000 | Monte Carlo samples}"
                                   "{seed       | 20181206 | Monte Carlo seed}"
                                   "{help h     |        | print this help}");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    const Vec3d X(parser.get<double>("x"), parser.get<double>("y"), parser.get<double>("z"));
    const double sigmaP = parser.get<double>("sigma-p");
    const int samples = parser.get<int>("samples"), seed = parser.get<int>("seed");
    if (!parser.check() || !(sigmaP > 0) || samples < 2)
    {
        parser.printErrors();
        std::cerr << "need sigma-p > 0 and samples >= 2\n";
        return 2;
    }
    try
    {
        // 1. The paper's rig: 1600 x 1200 px, f = 25 mm, 6 um pixels, k1 = 0.1, 200 mm baseline, 0.1 rad toe-in.
        const Ptr<su::ImageFormationModel> rig = su::builtinModel("paper-rig");

        // 2. The true image points: X projected into both views (u1, v1, u2, v2), px.
        Mat p(1, 4, CV_64F);
        for (int view = 0; view < 2; ++view)
        {
            Vec2d q;
            if (rig->projectPoint(view, X, q) != su::STATUS_OK || !rig->isInImage(view, Point2d(q[0], q[1])))
            {
                std::cerr << "view " << view + 1 << " does not see the point " << X << "\n";
                return 2;
            }
            p.at<double>(2 * view) = q[0];
            p.at<double>(2 * view + 1) = q[1];
        }

        // 3. The algorithm T: optimal triangulation (reprojection error, eq. 4) weighted by Sigma_p = sigma_p^2 I.
        //    The image noise is the same Sigma_p: InputErrors::imagePointCov left empty means the triangulator's.
        const Ptr<su::Triangulator> tri = su::Triangulator::create(rig, Mat(1, 1, CV_64F, Scalar(sigmaP * sigmaP)));
        const su::InputErrors errors;

        // 4. The three methods: the paper's UT parameters (alpha 1, beta 0, kappa 4) are the defaults.
        su::MonteCarloPropagator::Params mc;
        mc.numSamples = samples;
        mc.seed = seed;
        const std::vector<std::pair<String, Ptr<su::ErrorPropagator>>> methods = {
            {"linearization", su::LinearizationPropagator::create()},
            {"unscented", su::UnscentedPropagator::create()},
            {"monte carlo", su::MonteCarloPropagator::create(mc)}};

        // 5. Propagate and print: mean, bias, sigma (mm) and the 0.9545 ellipsoid's semi-axes (mm).
        std::cout << format("point (%g, %g, %g) mm, sigma_p = %g px\n", X[0], X[1], X[2], sigmaP);
        std::cout << "method          mean z (mm)  bias z (mm)  sigma x    sigma y    sigma z    ellipsoid 0.9545 semi-axes\n";
        for (const auto& m : methods)
        {
            const su::PointUncertainty u = m.second->propagatePoint(tri, p, errors);
            if (u.status != su::STATUS_OK)
            {
                std::cout << format("%-15s %s\n", m.first.c_str(), su::statusName(u.status).c_str());
                continue;
            }
            const Vec3d s = u.sigma(), a = u.ellipsoid(0.9545).semiAxes;
            std::cout << format("%-15s %11.4f  %11.5f  %9.5f  %9.5f  %9.4f    %.4f %.4f %.4f\n", m.first.c_str(),
                                u.mean[2], u.bias[2], s[0], s[1], s[2], a[0], a[1], a[2]);
        }
    }
    catch (const cv::Exception& e)
    {
        std::cerr << e.err << "\n";
        return 2;
    }
    return 0;
}
