// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The segment experiment of Gorevoy et al. 2018 (section 3, Fig. 8-9) in miniature: the paper's prism
// endoscope, a segment of length r along x (or z) at depth z, sigma_p on every image coordinate. Prints the
// length's mean, bias and sigma and its interval of probability P: E[r] -+ z_P sigma_r by linearization and by
// the unscented transform, the paper's interval analysis over the UT points' confidence box, and Monte Carlo's
// percentile interval (with its standard errors).
//   prism_segment_interval --z=25 --axis=x --sigma-p=0.3 --samples=100000
#include <iostream>

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty.hpp"

using namespace cv;
namespace su = cv::stereo_uncertainty;

int main(int argc, char** argv)
{
    const CommandLineParser parser(argc, argv,
                                   "{z           | 25     | depth of the segment's centre, mm; the endoscope works at 10-40}"
                                   "{length      | 1      | true length r, mm}"
                                   "{axis        | x      | the segment's direction: x or z}"
                                   "{sigma-p     | 0.3    | image noise, px}"
                                   "{probability | 0.9545 | P of the intervals}"
                                   "{samples     | 100000 | Monte Carlo samples}"
                                   "{help h      |        | print this help}");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    const double z = parser.get<double>("z"), r = parser.get<double>("length"), sigmaP = parser.get<double>("sigma-p");
    const double P = parser.get<double>("probability");
    const String axis = parser.get<String>("axis");
    const int samples = parser.get<int>("samples");
    if (!parser.check() || !(r > 0) || !(sigmaP > 0) || !(P > 0 && P < 1) || samples < 2 || (axis != "x" && axis != "z"))
    {
        parser.printErrors();
        std::cerr << "need length > 0, sigma-p > 0, 0 < probability < 1, samples >= 2, axis x or z\n";
        return 2;
    }
    try
    {
        // 1. The paper's endoscope: one sensor split by a prism into two views; triangulation by ray distance (eq. 6).
        const Ptr<su::ImageFormationModel> endoscope = su::builtinModel("paper-endoscope");
        const Ptr<su::Triangulator> tri = su::Triangulator::create(endoscope, Mat(1, 1, CV_64F, Scalar(sigmaP * sigmaP)));
        const su::InputErrors errors;  // the image noise: the triangulator's Sigma_p (imagePointCov empty)

        // 2. The true end points (mm) and their image points: one row (u1, v1, u2, v2) per point.
        const Vec3d half = axis == "x" ? Vec3d(r / 2, 0, 0) : Vec3d(0, 0, r / 2);
        const Mat X = (Mat_<double>(2, 3) << -half[0], 0, z - half[2], half[0], 0, z + half[2]);
        Mat p(2, 4, CV_64F);
        for (int j = 0; j < 2; ++j)
            for (int view = 0; view < 2; ++view)
            {
                Vec2d q;
                if (endoscope->projectPoint(view, Vec3d(X.ptr<double>(j)), q) != su::STATUS_OK)
                {
                    std::cerr << "view " << view + 1 << " does not see end point " << j + 1 << "\n";
                    return 2;
                }
                p.at<double>(j, 2 * view) = q[0];
                p.at<double>(j, 2 * view + 1) = q[1];
            }

        // 3. The measurement r = |x2 - x1| and the methods: (propagator, analysis).
        const Ptr<su::Measurement> segment = su::SegmentLength::create();
        su::MonteCarloPropagator::Params mc;
        mc.numSamples = samples;
        const Ptr<su::ErrorPropagator> ut = su::UnscentedPropagator::create();
        struct Method { const char* name; Ptr<su::ErrorPropagator> propagator; int analysis; };
        const Method methods[] = {{"linearization", su::LinearizationPropagator::create(), su::ANALYSIS_MOMENTS},
                                  {"unscented", ut, su::ANALYSIS_MOMENTS},
                                  {"UT + interval analysis", ut, su::ANALYSIS_INTERVAL},
                                  {"monte carlo", su::MonteCarloPropagator::create(mc), su::ANALYSIS_MOMENTS}};

        // 4. Estimate and print each method's moments and interval (mm).
        std::cout << format("%s-segment, r = %g mm at z = %g mm, sigma_p = %g px, P = %g\n", axis.c_str(), r, z, sigmaP, P);
        std::cout << "method                  mean (mm)   bias (mm)   sigma (mm)  interval (mm)\n";
        for (const Method& m : methods)
        {
            su::MeasurementPropagator::Params params;
            params.analysis = m.analysis;
            params.probability = P;
            const su::MeasurementUncertainty u =
                su::MeasurementPropagator::create(m.propagator, params)->estimate(tri, segment, p, errors, X);
            if (u.status != su::MEASUREMENT_OK)
            {
                std::cout << format("%-23s %s\n", m.name, su::measurementStatusName(u.status).c_str());
                continue;
            }
            std::cout << format("%-23s %9.5f  %10.5f  %10.5f   [%.5f, %.5f]", m.name, u.mean, u.bias, u.sigma,
                                u.interval.lower, u.interval.upper);
            if (u.numSamples > 0)  // Monte Carlo: the standard errors of the percentile bounds
                std::cout << format(" (+- %.5f, %.5f)", u.stderrLower, u.stderrUpper);
            std::cout << "\n";
        }
    }
    catch (const cv::Exception& e)
    {
        std::cerr << e.err << "\n";
        return 2;
    }
    return 0;
}
