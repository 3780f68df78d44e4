// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// validate_real_rig: are the predicted errors right on real images? Leave one chessboard pair out, calibrate the
// rig on the others (calibrateStereoRig: Sigma_k by the jackknife, sigma_p), triangulate the held-out board and
// measure its adjacent-corner lengths (truth: one square), and compare with the prediction (linearization, image
// noise + calibration error, all the board's points jointly). The same with OpenCV's diagonal standard
// deviations (calibrateCameraExtended) in place of Sigma_k is the negative control.
//
//   stereo_uncertainty corners --images stereo_calib.xml --board 9x6 --output corners.csv
//   validate_real_rig --corners corners.csv --image-size 640x480 --board 9x6 --output out/validation
// writes out/validation/lengths.csv (one row per held-out length), pairs.csv (one row per held-out pair) and
// summary.json, and prints the table; samples/validate_real_rig/plot_validation.py plots them.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "opencv2/core/utility.hpp"
#include "opencv2/stereo_uncertainty.hpp"

namespace su = cv::stereo_uncertainty;

namespace {

struct Pair
{
    int index;
    std::vector<cv::Point2f> left, right;
};

//! The corners CSV of `stereo_uncertainty corners`: pair,corner,u1,v1,u2,v2, the corners of a pair in order.
std::vector<Pair> readCorners(const std::string& path, int numCorners)
{
    std::ifstream in(path);
    if (!in)
        CV_Error(cv::Error::StsObjectNotFound, path + ": cannot open the corners file");
    std::string line;
    std::getline(in, line);
    if (line.rfind("pair,corner,u1,v1,u2,v2", 0) != 0)
        CV_Error(cv::Error::StsParseError, path + ": expected the header pair,corner,u1,v1,u2,v2");
    std::vector<Pair> pairs;
    for (int lineNo = 2; std::getline(in, line); ++lineNo)
    {
        if (line.empty())
            continue;
        int pair, corner;
        float u1, v1, u2, v2;
        char c[5];
        std::istringstream ss(line);
        if (!(ss >> pair >> c[0] >> corner >> c[1] >> u1 >> c[2] >> v1 >> c[3] >> u2 >> c[4] >> v2))
            CV_Error(cv::Error::StsParseError, cv::format("%s:%d: not a row pair,corner,u1,v1,u2,v2", path.c_str(), lineNo));
        if (pairs.empty() || pairs.back().index != pair)
            pairs.push_back({pair, {}, {}});
        if ((int)pairs.back().left.size() != corner)
            CV_Error(cv::Error::StsParseError, cv::format("%s: pair %d does not list its corners in order", path.c_str(), pair));
        pairs.back().left.emplace_back(u1, v1);
        pairs.back().right.emplace_back(u2, v2);
    }
    for (const Pair& p : pairs)
        if ((int)p.left.size() != numCorners)
            CV_Error(cv::Error::StsParseError, cv::format("%s: pair %d has %d corners, the board %d", path.c_str(), p.index,
                                                          (int)p.left.size(), numCorners));
    return pairs;
}

//! Sigma_k of OpenCV's per-camera standard deviations (2 x 18, calibrateCameraExtended's order), diagonal, no R, T.
cv::Mat opencvDiagonalCovariance(const su::PinholeRigModel& rig, const cv::Mat& sd)
{
    static const char* names[18] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3",
                                    "k4", "k5", "k6", "s1", "s2", "s3", "s4", "taux", "tauy"};
    const std::vector<cv::String> k = rig.paramNames();
    cv::Mat cov = cv::Mat::zeros((int)k.size(), (int)k.size(), CV_64F);
    for (int i = 0; i < (int)k.size(); ++i)
        for (int view = 0; view < 2; ++view)
            for (int j = 0; j < 18; ++j)
                if (k[i] == cv::format("view%d.%s", view, names[j]))
                    cov.at<double>(i, i) = sd.at<double>(view, j) * sd.at<double>(view, j);
    return cov;
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

//! 1.4826 * the median absolute deviation from the median: the standard deviation for normal data, robustly.
double robustSigma(const std::vector<double>& v)
{
    const double m = median(v);
    std::vector<double> d;
    for (double x : v)
        d.push_back(std::abs(x - m));
    return 1.4826 * median(d);
}

//! The predicted covariance of the lengths: G C_X G^T, G the gradients of |x_a - x_b| (rows per length).
cv::Mat lengthCovariance(const cv::Mat& X, const cv::Mat& CX, const std::vector<cv::Vec2i>& segs)
{
    cv::Mat G = cv::Mat::zeros((int)segs.size(), CX.rows, CV_64F);
    for (int s = 0; s < (int)segs.size(); ++s)
    {
        const cv::Vec3d d = cv::Vec3d(X.ptr<double>(segs[s][1])) - cv::Vec3d(X.ptr<double>(segs[s][0]));
        const cv::Vec3d u = d / cv::norm(d);
        for (int j = 0; j < 3; ++j)
        {
            G.at<double>(s, 3 * segs[s][1] + j) = u[j];
            G.at<double>(s, 3 * segs[s][0] + j) = -u[j];
        }
    }
    return G * CX * G.t();
}

struct Prediction
{
    cv::Mat cov;  // lengths' covariance
    std::vector<double> z;
    double spreadPredicted2 = 0;  // E sum (L_i - mean)^2
    double sigmaMean = 0;
};

Prediction predict(const cv::Mat& CL, const std::vector<double>& L, double truth)
{
    Prediction p;
    p.cov = CL;
    const int n = (int)L.size();
    for (int i = 0; i < n; ++i)
        p.z.push_back((L[i] - truth) / std::sqrt(CL.at<double>(i, i)));
    const double total = cv::sum(CL)[0];  // 1^T C 1
    p.spreadPredicted2 = cv::trace(CL)[0] - total / n;
    p.sigmaMean = std::sqrt(total) / n;
    return p;
}

}  // namespace

int main(int argc, char** argv)
{
    // Options: --key value or --key=value.
    std::map<std::string, std::string> opt = {{"image-size", "640x480"}, {"board", "9x6"}, {"square", "1"}};
    const char* const usage =
        "usage: validate_real_rig --corners C.csv --output DIR [--image-size 640x480] [--board 9x6] [--square 1]\n"
        "Leave-one-pair-out validation of the predicted length errors on real chessboard images.\n"
        "  --corners C.csv   corners of `stereo_uncertainty corners` (pair,corner,u1,v1,u2,v2)\n"
        "  --output DIR      output directory (lengths.csv, pairs.csv, summary.json)\n"
        "  --image-size WxH  image size, px\n"
        "  --board WxH       inner corners per row and column\n"
        "  --square S        side of a square (the unit of the lengths)\n";
    for (int i = 1; i < argc; ++i)
    {
        std::string key = argv[i], value;
        if (key == "--help" || key == "-h")
        {
            std::cout << usage;
            return 0;
        }
        const size_t eq = key.find('=');
        if (key.rfind("--", 0) != 0)
        {
            std::cerr << "validate_real_rig: unexpected argument '" << key << "'" << std::endl;
            return 2;
        }
        if (eq != std::string::npos)
        {
            value = key.substr(eq + 1);
            key = key.substr(2, eq - 2);
        }
        else if (i + 1 < argc)
        {
            key = key.substr(2);
            value = argv[++i];
        }
        else
        {
            std::cerr << "validate_real_rig: option '" << key << "' needs a value" << std::endl;
            return 2;
        }
        if (key != "corners" && key != "output" && key != "image-size" && key != "board" && key != "square")
        {
            std::cerr << "validate_real_rig: unknown option '--" << key << "'" << std::endl;
            return 2;
        }
        opt[key] = value;
    }
    if (!opt.count("corners") || !opt.count("output"))
    {
        std::cerr << "validate_real_rig: --corners and --output are required (--help)" << std::endl;
        return 2;
    }
    try
    {
        int bw = 0, bh = 0, iw = 0, ih = 0;
        if (std::sscanf(opt["board"].c_str(), "%dx%d", &bw, &bh) != 2 || bw < 2 || bh < 2 ||
            std::sscanf(opt["image-size"].c_str(), "%dx%d", &iw, &ih) != 2 || iw < 1 || ih < 1)
            CV_Error(cv::Error::StsBadArg, "--board and --image-size are WxH");
        char* end = nullptr;
        const double square = std::strtod(opt["square"].c_str(), &end);
        if (*end != '\0' || !(square > 0) || !std::isfinite(square))
            CV_Error(cv::Error::StsBadArg, "--square must be a positive number, got '" + opt["square"] + "'");
        const std::string outDir = opt["output"];
        const std::vector<Pair> pairs = readCorners(opt["corners"], bw * bh);
        const int P = (int)pairs.size();
        std::filesystem::create_directories(outDir);
        if (P < 5)
            CV_Error(cv::Error::StsBadSize, "need at least 5 pairs (one held out, the others calibrate)");

        // 1. The board and its adjacent-corner segments (row-major corners): (W-1)H along rows, W(H-1) along columns.
        std::vector<cv::Point3f> board;
        for (int y = 0; y < bh; ++y)
            for (int x = 0; x < bw; ++x)
                board.emplace_back((float)(x * square), (float)(y * square), 0.f);
        std::vector<cv::Vec2i> segs;
        for (int y = 0; y < bh; ++y)
            for (int x = 0; x < bw; ++x)
            {
                if (x + 1 < bw)
                    segs.emplace_back(y * bw + x, y * bw + x + 1);
                if (y + 1 < bh)
                    segs.emplace_back(y * bw + x, (y + 1) * bw + x);
            }

        const auto calibrate = [&](const std::vector<int>& use) {
            std::vector<std::vector<cv::Point3f>> obj;
            std::vector<std::vector<cv::Point2f>> l, r;
            for (int i : use)
            {
                obj.push_back(board);
                l.push_back(pairs[i].left);
                r.push_back(pairs[i].right);
            }
            cv::Mat K1, D1, K2, D2, R, T;
            return su::calibrateStereoRig(obj, l, r, K1, D1, K2, D2, cv::Size(iw, ih), R, T);
        };

        // 2. Suspect pairs (a pose fit much worse than the others', e.g. an unsynchronised capture) are left out.
        std::vector<int> all(P);
        for (int i = 0; i < P; ++i)
            all[i] = i;
        const su::StereoRigCalibration full = calibrate(all);
        std::vector<int> good, suspects;
        for (int i = 0; i < P; ++i)
            (full.suspect[i] ? suspects : good).push_back(i);

        // 3. Each good pair in turn is held out; the other good pairs calibrate the rig.
        std::ofstream lengths(outDir + "/lengths.csv"), pairsOut(outDir + "/pairs.csv");
        lengths << "pair,segment,length,sigma,sigma_image,sigma_control,z,z_control\n";
        pairsOut << "pair,mean_deviation,sigma_mean,sigma_mean_control,z_mean,z_mean_control,spread_observed,"
                    "spread_predicted,sigma_p,jackknife_over_analytic\n";
        std::vector<double> zAll, zCtrlAll;
        double obsSpread2 = 0, predSpread2 = 0, predSpread2Ctrl = 0;
        std::vector<double> zMeans, zMeansCtrl, meanDevs;
        for (int h : good)
        {
            std::vector<int> use;
            for (int i : good)
                if (i != h)
                    use.push_back(i);
            const su::StereoRigCalibration c = calibrate(use);
            const double sigmaP = c.imagePointSigma;
            const cv::Ptr<su::Triangulator> tri = su::Triangulator::create(c.rig, cv::Mat(1, 1, CV_64F, cv::Scalar(sigmaP * sigmaP)));
            cv::Mat imagePoints((int)board.size(), 4, CV_64F);
            for (int j = 0; j < (int)board.size(); ++j)
            {
                imagePoints.at<double>(j, 0) = pairs[h].left[j].x;
                imagePoints.at<double>(j, 1) = pairs[h].left[j].y;
                imagePoints.at<double>(j, 2) = pairs[h].right[j].x;
                imagePoints.at<double>(j, 3) = pairs[h].right[j].y;
            }
            const cv::Ptr<su::ErrorPropagator> lin = su::LinearizationPropagator::create();
            su::InputErrors image, withCalib, control;
            image.imagePointCov = withCalib.imagePointCov = control.imagePointCov = tri->getImagePointCov()(cv::Rect(0, 0, 4, 4));
            withCalib.paramCov = c.paramCovariance;
            control.paramCov = opencvDiagonalCovariance(*c.rig, c.opencvStdDeviationsIntrinsics);
            // All the board's points jointly: with calibration error their errors are correlated.
            const su::PointSetUncertainty uFull = lin->propagatePoints(tri, imagePoints, withCalib);
            const su::PointSetUncertainty uImage = lin->propagatePoints(tri, imagePoints, image);
            const su::PointSetUncertainty uCtrl = lin->propagatePoints(tri, imagePoints, control);
            CV_Assert(uFull.status == su::STATUS_OK && uImage.status == su::STATUS_OK && uCtrl.status == su::STATUS_OK);
            const cv::Mat X = uFull.mean;  // the triangulated corners, camera 1's frame
            std::vector<double> L;
            for (const cv::Vec2i& s : segs)
                L.push_back(cv::norm(cv::Vec3d(X.ptr<double>(s[1])) - cv::Vec3d(X.ptr<double>(s[0]))));
            const Prediction pf = predict(lengthCovariance(X, uFull.covariance, segs), L, square);
            const Prediction pi = predict(lengthCovariance(X, uImage.covariance, segs), L, square);
            const Prediction pc = predict(lengthCovariance(X, uCtrl.covariance, segs), L, square);
            double mean = 0;
            for (double x : L)
                mean += x / L.size();
            double ss = 0;
            for (int i = 0; i < (int)L.size(); ++i)
            {
                ss += (L[i] - mean) * (L[i] - mean);
                lengths << cv::format("%d,%d,%.10g,%.6g,%.6g,%.6g,%.6g,%.6g\n", pairs[h].index, i, L[i],
                                      std::sqrt(pf.cov.at<double>(i, i)), std::sqrt(pi.cov.at<double>(i, i)),
                                      std::sqrt(pc.cov.at<double>(i, i)), pf.z[i], pc.z[i]);
            }
            zAll.insert(zAll.end(), pf.z.begin(), pf.z.end());
            zCtrlAll.insert(zCtrlAll.end(), pc.z.begin(), pc.z.end());
            obsSpread2 += ss;
            predSpread2 += pf.spreadPredicted2;
            predSpread2Ctrl += pc.spreadPredicted2;
            const double dev = mean - square;
            meanDevs.push_back(dev);
            zMeans.push_back(dev / pf.sigmaMean);
            zMeansCtrl.push_back(dev / pc.sigmaMean);
            std::vector<double> ra;
            for (int i = 0; i < c.paramCovariance.rows; ++i)
                if (c.paramCovarianceAnalytic.at<double>(i, i) > 0)
                    ra.push_back(std::sqrt(c.paramCovarianceJackknife.at<double>(i, i) / c.paramCovarianceAnalytic.at<double>(i, i)));
            pairsOut << cv::format("%d,%.6g,%.6g,%.6g,%.4f,%.4f,%.6g,%.6g,%.5f,%.3f\n", pairs[h].index, dev, pf.sigmaMean,
                                   pc.sigmaMean, zMeans.back(), zMeansCtrl.back(), std::sqrt(ss / (L.size() - 1)),
                                   std::sqrt(pf.spreadPredicted2 / (L.size() - 1)), sigmaP, median(ra));
        }

        // 4. The figures.
        const auto fractionBelow2 = [](const std::vector<double>& z) {
            return (double)std::count_if(z.begin(), z.end(), [](double x) { return std::abs(x) < 2; }) / z.size();
        };
        const auto rms = [](const std::vector<double>& z) {
            double s = 0;
            for (double x : z)
                s += x * x;
            return std::sqrt(s / z.size());
        };
        double meanDev = 0;
        for (double d : meanDevs)
            meanDev += d / meanDevs.size();
        const double zRobust = robustSigma(zAll), zRobustCtrl = robustSigma(zCtrlAll);
        const double frac = fractionBelow2(zAll), fracCtrl = fractionBelow2(zCtrlAll);
        const double spread = std::sqrt(obsSpread2 / predSpread2), spreadCtrl = std::sqrt(obsSpread2 / predSpread2Ctrl);
        const bool pass = zRobust >= 0.8 && zRobust <= 1.25 && frac >= 0.9 && spread >= 0.8 && spread <= 1.25;
        const bool ctrlPass = zRobustCtrl >= 0.8 && zRobustCtrl <= 1.25 && fracCtrl >= 0.9 && spreadCtrl >= 0.8 && spreadCtrl <= 1.25;
        cv::FileStorage fs(outDir + "/summary.json", cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON);
        fs << "pairs" << P << "suspect_pairs" << "[";
        for (int i : suspects)
            fs << pairs[i].index;
        fs << "]" << "held_out_pairs" << (int)good.size() << "lengths" << (int)zAll.size();
        fs << "length_unit" << "square" << "square" << square;
        fs << "full_calibration" << "{" << "rms" << full.rms << "image_point_sigma" << full.imagePointSigma
           << "left_right_correlation" << full.leftRightCorrelation << "}";
        fs << "sigma_k" << "{" << "z_robust_sigma" << zRobust << "z_rms" << rms(zAll) << "fraction_abs_z_below_2" << frac
           << "spread_ratio" << spread << "z_mean_rms" << rms(zMeans) << "pass" << (int)pass << "}";
        fs << "control_opencv_diagonal" << "{" << "z_robust_sigma" << zRobustCtrl << "z_rms" << rms(zCtrlAll)
           << "fraction_abs_z_below_2" << fracCtrl << "spread_ratio" << spreadCtrl << "z_mean_rms" << rms(zMeansCtrl)
           << "pass" << (int)ctrlPass << "}";
        fs << "mean_length_deviation" << meanDev << "mean_length_deviation_relative" << meanDev / square;
        fs.release();

        std::cout << cv::format("%d pairs, suspect (left out):", P);
        for (int i : suspects)
            std::cout << " " << pairs[i].index;
        std::cout << cv::format("; %d held-out pairs x %d lengths\n", (int)good.size(), (int)segs.size());
        std::cout << cv::format("%-34s %12s %14s\n", "", "Sigma_k", "OpenCV diag.");
        std::cout << cv::format("%-34s %12.3f %14.3f   [0.8, 1.25]\n", "z robust sigma (1.4826 MAD)", zRobust, zRobustCtrl);
        std::cout << cv::format("%-34s %12.3f %14.3f   >= 0.90\n", "fraction |z| < 2", frac, fracCtrl);
        std::cout << cv::format("%-34s %12.3f %14.3f   [0.8, 1.25]\n", "within-pair spread obs./pred.", spread, spreadCtrl);
        std::cout << cv::format("%-34s %12.3f %14.3f   ~1\n", "RMS of per-pair mean z", rms(zMeans), rms(zMeansCtrl));
        std::cout << cv::format("%-34s %12s %14s\n", "acceptance", pass ? "pass" : "FAIL", ctrlPass ? "pass" : "fail");
        std::cout << cv::format("mean length - 1 square over the held-out pairs: %+.4f (%+.2f%%)\n", meanDev, 100 * meanDev / square);
        return 0;
    }
    catch (const cv::Exception& e)
    {
        std::cerr << "validate_real_rig: " << e.err << std::endl;
        return 2;
    }
}
