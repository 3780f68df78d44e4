// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// `corners` and `calibrate`: chessboard corners of every pair of an image list, and the calibration of the rig
// with its full covariance (calibrateStereoRig), written as the module's calibration file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

#include "opencv2/calib3d.hpp"
#include "opencv2/imgcodecs.hpp"

#include "commands.hpp"
#include "options.hpp"
#include "table_io.hpp"

namespace su_tool {

using namespace cv::stereo_uncertainty;

namespace {

const char* const kImagesHelp =
    "image list in the format of OpenCV's samples/data/stereo_calib.xml: a node 'imagelist' of file names, left "
    "and right alternating, relative to the list file's folder";
const char* const kBoardHelp = "inner corners of the chessboard per row and per column, WxH (OpenCV's images: 9x6)";

//! One stereo pair of the list: its index in the list and its two file names (as resolved).
struct ImagePair
{
    int index;
    std::string left, right;
};

cv::Size parseSize(const std::string& text, const std::string& what)
{
    const size_t x = text.find('x');
    if (x == std::string::npos)
        throw UsageError(what + ": '" + text + "' is not WxH");
    const double w = parseNumber(text.substr(0, x), what), h = parseNumber(text.substr(x + 1), what);
    if (w != std::floor(w) || h != std::floor(h) || w < 2 || h < 2 || w > 1e5 || h > 1e5)
        throw UsageError(what + ": '" + text + "' must be two integers >= 2, WxH");
    return cv::Size((int)w, (int)h);
}

std::vector<ImagePair> readImageList(const std::string& path)
{
    std::vector<std::string> names;
    try
    {
        cv::FileStorage fs(path, cv::FileStorage::READ);
        if (!fs.isOpened())
            throw UsageError(path + ": cannot read the image list (not a readable XML/YAML/JSON file)");
        const cv::FileNode list = fs["imagelist"];
        if (list.type() != cv::FileNode::SEQ)
            throw UsageError(path + ": the image list needs a sequence node 'imagelist' of file names");
        for (const cv::FileNode& n : list)
        {
            if (!n.isString())
                throw UsageError(path + ": every entry of 'imagelist' must be a file name");
            names.push_back((std::string)n);
        }
    }
    catch (const cv::Exception& e)
    {
        throw UsageError(path + ": cannot read the image list: " + e.err);
    }
    if (names.empty() || names.size() % 2)
        throw UsageError(path + ": 'imagelist' must hold left and right file names alternating (an even number, "
                                "at least 2), got " + std::to_string(names.size()));
    const size_t slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
    const auto resolve = [&](const std::string& n) { return !n.empty() && n[0] == '/' ? n : dir + n; };
    std::vector<ImagePair> pairs;
    for (size_t i = 0; i < names.size(); i += 2)
        pairs.push_back({(int)(i / 2), resolve(names[i]), resolve(names[i + 1])});
    return pairs;
}

cv::Mat readImage(const std::string& path)
{
    const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty())
        throw UsageError(path + ": cannot read the image (missing, or not an image)");
    return img;
}

//! The corners of one pair: per corner (u1, v1, u2, v2), row-major on the board.
struct PairCorners
{
    int pair;
    std::vector<cv::Point2f> left, right;
};

/** findChessboardCorners also finds a part of a larger board (8x6 on a 9x6 board): a --board smaller than the
board would silently calibrate on a sub-board. The first image with a board must not show one a row or a column
larger. */
void checkNotSubBoard(const cv::Mat& img, cv::Size board, const std::string& file)
{
    for (const cv::Size larger : {cv::Size(board.width + 1, board.height), cv::Size(board.width, board.height + 1)})
    {
        std::vector<cv::Point2f> corners;
        if (cv::findChessboardCorners(img, larger, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
            throw UsageError(file + ": the image shows a board of " + std::to_string(larger.width) + "x" +
                             std::to_string(larger.height) + " inner corners or more, larger than --board " +
                             std::to_string(board.width) + "x" + std::to_string(board.height) +
                             " (give the whole board's inner corners)");
    }
}

/** Corners of every pair of the list. A pair where either image has no full board is left out, with a line in
`skipped` (printed on stderr once the command succeeds, so that an error stays one line); an unreadable image
or images of different sizes are errors. findChessboardCorners numbers a board from either end: the right image's
corners are reversed when its first-to-last corner direction opposes the left image's, so that a corner index is
the same physical corner in both images (the cameras of a rig see the board the same way up). */
std::vector<PairCorners> detectPairs(const std::vector<ImagePair>& pairs, cv::Size board, cv::Size& imageSize,
                                     std::vector<std::string>& skipped)
{
    std::vector<PairCorners> out;
    imageSize = cv::Size();
    for (const ImagePair& p : pairs)
    {
        PairCorners c{p.index, {}, {}};
        bool found = true;
        for (int side = 0; side < 2; ++side)
        {
            const std::string& file = side ? p.right : p.left;
            const cv::Mat img = readImage(file);
            if (imageSize.empty())
                imageSize = img.size();
            else if (img.size() != imageSize)
                throw UsageError(file + ": image size " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                                 " differs from the first image's " + std::to_string(imageSize.width) + "x" +
                                 std::to_string(imageSize.height));
            if (found && !detectChessboardCorners(img, board, side ? c.right : c.left))
            {
                skipped.push_back("pair " + std::to_string(p.index) + ": no " + std::to_string(board.width) + "x" +
                                  std::to_string(board.height) + " chessboard found in " + file + "; pair left out");
                found = false;
            }
        }
        if (!found)
            continue;
        if (out.empty())
            checkNotSubBoard(readImage(p.left), board, p.left);
        if ((c.left.back() - c.left.front()).dot(c.right.back() - c.right.front()) < 0)
            std::reverse(c.right.begin(), c.right.end());
        out.push_back(c);
    }
    return out;
}

void printSkipped(const std::vector<std::string>& skipped)
{
    for (const std::string& s : skipped)
        std::cerr << s << std::endl;
}

//! Reads a corners CSV (pair,corner,u1,v1,u2,v2) back into pairs; every pair must have every corner of the board.
std::vector<PairCorners> readCornersCsv(const std::string& path, cv::Size board)
{
    const Table t = readCsvTable(path, {"pair", "corner", "u1", "v1", "u2", "v2"});
    const int n = board.area();
    std::vector<PairCorners> out;
    for (size_t r = 0; r < t.rows.size(); ++r)
    {
        const std::vector<double>& row = t.rows[r];
        const int pair = (int)row[0], corner = (int)row[1];
        if (row[0] != pair || row[1] != corner || pair < 0 || corner < 0 || corner >= n)
            throw UsageError(path + ": row " + std::to_string(r + 1) + ": pair must be an integer >= 0 and corner one "
                             "in [0, " + std::to_string(n) + ") for a " + std::to_string(board.width) + "x" +
                             std::to_string(board.height) + " board");
        if (out.empty() || out.back().pair != pair)
            out.push_back({pair, {}, {}});
        PairCorners& c = out.back();
        if ((int)c.left.size() != corner)
            throw UsageError(path + ": row " + std::to_string(r + 1) + ": pair " + std::to_string(pair) +
                             " must list its corners 0.." + std::to_string(n - 1) + " in order");
        c.left.emplace_back((float)row[2], (float)row[3]);
        c.right.emplace_back((float)row[4], (float)row[5]);
    }
    for (const PairCorners& c : out)
        if ((int)c.left.size() != n)
            throw UsageError(path + ": pair " + std::to_string(c.pair) + " has " + std::to_string(c.left.size()) +
                             " corners, a " + std::to_string(board.width) + "x" + std::to_string(board.height) +
                             " board has " + std::to_string(n));
    return out;
}

std::vector<double> row(const cv::Mat& m, int r) { return std::vector<double>(m.ptr<double>(r), m.ptr<double>(r) + m.cols); }

std::vector<double> sqrtDiagonal(const cv::Mat& cov)
{
    std::vector<double> s;
    for (int i = 0; i < cov.rows; ++i)
        s.push_back(std::sqrt(std::max(0., cov.at<double>(i, i))));
    return s;
}

}  // namespace

int cmdCorners(int argc, char** argv)
{
    Options opts("corners",
                 "Finds the chessboard corners of every pair of an image list (sub-pixel, with a refinement window "
                 "sized to the corner spacing) and writes pair,corner,u1,v1,u2,v2 (pair: 0-based index in the list; "
                 "corner: row-major index on the board, the same physical corner in both images; px). A pair where "
                 "either image has no full board is left out and reported on stderr.",
                 {{"images", "LIST", "", true, kImagesHelp},
                  {"board", "WxH", "", true, kBoardHelp},
                  {"output", "C.csv", "", true, "the corners, CSV"}});
    if (!opts.parse(argc, argv, 2))
        return 0;
    const std::string out = opts.str("output"), list = opts.str("images");
    if (outputFormat(out) != "csv")
        throw UsageError(out + ": corners writes a CSV file (.csv)");
    const cv::Size board = parseSize(opts.str("board"), "--board");
    const std::vector<ImagePair> pairs = readImageList(list);
    cv::Size imageSize;
    std::vector<std::string> skipped;
    const std::vector<PairCorners> found = detectPairs(pairs, board, imageSize, skipped);
    if (found.empty())
        throw UsageError(list + ": no " + opts.str("board") + " chessboard found in both images of any pair");
    AtomicFileWriter file(out);
    {
        std::ofstream os(file.temporaryName());
        if (!os)
            throw UsageError(out + ": cannot open the file for writing");
        os << "pair,corner,u1,v1,u2,v2\n";
        for (const PairCorners& c : found)
            for (size_t j = 0; j < c.left.size(); ++j)
                os << cv::format("%d,%d,%.9g,%.9g,%.9g,%.9g\n", c.pair, (int)j, c.left[j].x, c.left[j].y, c.right[j].x,
                                 c.right[j].y);
        if (!os.flush())
            throw UsageError(out + ": cannot write the file");
    }
    file.commit();
    printSkipped(skipped);
    std::cout << "corners: " << found.size() << " of " << pairs.size() << " pairs with a full " << opts.str("board")
              << " board, image size " << imageSize.width << "x" << imageSize.height << ", written to " << out << "\n";
    return 0;
}

int cmdCalibrate(int argc, char** argv)
{
    Options opts("calibrate",
                 "Calibrates a stereo rig from chessboard pairs with the full covariance of its calibration: "
                 "cv::calibrateCamera per camera and cv::stereoCalibrate as the start, one joint bundle adjustment, "
                 "corners beyond 4 sigma left out, the calibration covariance by the delete-one-pair jackknife "
                 "(default with >= 8 pairs) or analytically, and sigma_p from the difference of the two images' "
                 "residuals. Writes the module's calibration file (world frame = camera 1; lengths in the unit of "
                 "--square), usable by point, measure and triangulate --calib RIG.yml --calib-cov.",
                 {{"images", "LIST", "", false, std::string(kImagesHelp) + " (or --corners)"},
                  {"corners", "C.csv", "", false, "corners written by `corners` instead of --images (needs --image-size)"},
                  {"image-size", "WxH", "", false, "image size, px, with --corners"},
                  {"board", "WxH", "", true, kBoardHelp},
                  {"square", "S", "", true, "side of a square, in the length unit of the result (e.g. mm, or 1)"},
                  {"exclude", "I,J,...", "", false, "pairs (0-based indices in the list) to leave out"},
                  {"covariance", "M", "auto", false,
                   "jackknife, analytic, or auto (jackknife with >= 8 pairs, else analytic)"},
                  {"output", "RIG.yml", "", true, "the calibration file: .yml, .json or .xml"},
                  {"report", "R.json", "", false, "diagnostics: per pair RMS, outliers, suspect pairs; both covariances"}});
    if (!opts.parse(argc, argv, 2))
        return 0;
    const std::string out = opts.str("output");
    const std::string fmt = outputFormat(out);
    if (fmt == "csv")
        throw UsageError(out + ": the calibration is a .yml, .json or .xml file");
    const std::string report = opts.has("report") ? opts.str("report") : std::string();
    if (!report.empty() && outputFormat(report) == "csv")
        throw UsageError(report + ": the report is a .json, .yml or .xml file");
    const std::string method = opts.str("covariance");
    int covarianceMethod = CALIB_COVARIANCE_AUTO;
    if (method == "jackknife")
        covarianceMethod = CALIB_COVARIANCE_JACKKNIFE;
    else if (method == "analytic")
        covarianceMethod = CALIB_COVARIANCE_ANALYTIC;
    else if (method != "auto")
        throw UsageError("--covariance: '" + method + "' is not jackknife, analytic or auto");
    const cv::Size board = parseSize(opts.str("board"), "--board");
    const double square = opts.number("square");
    if (!(square > 0) || !std::isfinite(square))
        throw UsageError("--square must be a positive number");
    std::set<int> excluded;
    if (opts.has("exclude") && !opts.str("exclude").empty())
        for (const std::string& s : split(opts.str("exclude"), ','))
        {
            const double i = parseNumber(s, "--exclude");
            if (i != std::floor(i) || i < 0)
                throw UsageError("--exclude: '" + s + "' is not a pair index (an integer >= 0)");
            excluded.insert((int)i);
        }

    // The corners, from the images or from a corners file.
    const bool fromImages = opts.has("images") && !opts.str("images").empty();
    const bool fromCorners = opts.has("corners") && !opts.str("corners").empty();
    if (fromImages == fromCorners)
        throw UsageError("give exactly one of --images LIST and --corners C.csv");
    const std::string source = fromImages ? opts.str("images") : opts.str("corners");
    std::vector<ImagePair> list;
    std::vector<PairCorners> pairs;
    cv::Size imageSize;
    std::vector<std::string> skipped;
    if (fromImages)
    {
        if (opts.has("image-size"))
            throw UsageError("--image-size goes with --corners (with --images the images give it)");
        list = readImageList(source);
        pairs = detectPairs(list, board, imageSize, skipped);
    }
    else
    {
        if (!opts.has("image-size"))
            throw UsageError("--corners needs --image-size WxH");
        imageSize = parseSize(opts.str("image-size"), "--image-size");
        pairs = readCornersCsv(source, board);
    }
    if (pairs.empty())
        throw UsageError(source + ": no " + opts.str("board") + " chessboard found in both images of any pair");
    pairs.erase(std::remove_if(pairs.begin(), pairs.end(), [&](const PairCorners& c) { return excluded.count(c.pair) > 0; }),
                pairs.end());
    if (pairs.size() < 3)
        throw UsageError(source + ": " + std::to_string(pairs.size()) + " pairs with a full " + opts.str("board") +
                         " board in both images (after --exclude); calibration needs at least 3");

    std::vector<cv::Point3f> object;
    for (int y = 0; y < board.height; ++y)
        for (int x = 0; x < board.width; ++x)
            object.emplace_back((float)(x * square), (float)(y * square), 0.f);
    std::vector<std::vector<cv::Point3f>> objectPoints(pairs.size(), object);
    std::vector<std::vector<cv::Point2f>> left, right;
    for (const PairCorners& c : pairs)
    {
        left.push_back(c.left);
        right.push_back(c.right);
    }
    cv::Mat K1, D1, K2, D2, R, T;
    const StereoRigCalibration c = calibrateStereoRig(objectPoints, left, right, K1, D1, K2, D2, imageSize, R, T, 0,
                                                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-10),
                                                      covarianceMethod);
    Calibration calib;
    calib.model = c.rig;
    calib.paramCovariance = c.paramCovariance;
    calib.imagePointCovariance = cv::Mat::eye(4, 4, CV_64F) * (c.imagePointSigma * c.imagePointSigma);

    const std::vector<cv::String> names = c.rig->paramNames();
    const std::vector<double> sa = sqrtDiagonal(c.paramCovarianceAnalytic);
    const std::vector<double> sj = c.paramCovarianceJackknife.empty() ? std::vector<double>() : sqrtDiagonal(c.paramCovarianceJackknife);
    std::vector<double> ratios;
    for (size_t i = 0; i < sa.size() && !sj.empty(); ++i)
        if (sa[i] > 0)
            ratios.push_back(sj[i] / sa[i]);
    std::vector<double> sortedRatios = ratios;
    std::sort(sortedRatios.begin(), sortedRatios.end());
    std::vector<int> suspects;
    for (size_t i = 0; i < pairs.size(); ++i)
        if (c.suspect[i])
            suspects.push_back(pairs[i].pair);

    std::unique_ptr<AtomicFileWriter> reportFile;
    if (!report.empty())
    {
        reportFile.reset(new AtomicFileWriter(report));
        cv::FileStorage fs(reportFile->temporaryName(), fileStorageFlags(outputFormat(report)));
        if (!fs.isOpened())
            throw UsageError(report + ": cannot open the file for writing");
        fs << "source" << source << "board" << std::vector<int>{board.width, board.height} << "square" << square;
        fs << "length_unit" << "the unit of --square (board squares when --square 1)";
        fs << "image_size" << std::vector<int>{imageSize.width, imageSize.height};
        fs << "pairs_used" << (int)pairs.size();
        fs << "rms" << c.rms << "residual_sigma" << c.residualSigma << "dof" << c.degreesOfFreedom;
        fs << "image_point_sigma" << c.imagePointSigma << "image_point_sigma_dof" << c.imagePointSigmaDof;
        fs << "rms_over_sqrt2" << c.rms / std::sqrt(2.);
        fs << "left_right_correlation" << c.leftRightCorrelation;
        fs << "covariance" << (c.covarianceMethod == CALIB_COVARIANCE_JACKKNIFE ? "jackknife" : "analytic");
        fs << "param_names" << "[";
        for (const cv::String& n : names)
            fs << n;
        fs << "]";
        fs << "sigma_analytic" << sa;
        if (!sj.empty())
        {
            fs << "sigma_jackknife" << sj;
            fs << "jackknife_over_analytic" << "{" << "min" << sortedRatios.front() << "median"
               << sortedRatios[sortedRatios.size() / 2] << "max" << sortedRatios.back() << "}";
        }
        fs << "suspect_pairs" << suspects;
        fs << "per_pair" << "[";
        for (size_t i = 0; i < pairs.size(); ++i)
        {
            fs << "{" << "pair" << pairs[i].pair;
            if (fromImages)
                fs << "left" << list[pairs[i].pair].left << "right" << list[pairs[i].pair].right;
            fs << "rms_left" << c.perViewErrors.at<double>((int)i, 0) << "rms_right" << c.perViewErrors.at<double>((int)i, 1)
               << "pose_fit_rms" << c.poseFitRms.at<double>((int)i) << "outliers" << c.numOutliers[i]
               << "suspect" << c.suspect[i] << "}";
        }
        fs << "]";
        if (!c.opencvStdDeviationsIntrinsics.empty())
            fs << "opencv_std_deviations_intrinsics" << "{" << "names"
               << std::vector<std::string>{"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1",
                                           "s2", "s3", "s4", "taux", "tauy"}
               << "view0" << row(c.opencvStdDeviationsIntrinsics, 0) << "view1" << row(c.opencvStdDeviationsIntrinsics, 1)
               << "}";
        fs.release();
    }
    writeCalibration(out, calib);
    if (reportFile)
        reportFile->commit();
    printSkipped(skipped);

    std::cout << cv::format("calibrate: %d pairs, RMS %.4f px, residual sigma %.4f px, sigma_p %.4f px (left-right "
                            "correlation %.2f), covariance: %s\n",
                            (int)pairs.size(), c.rms, c.residualSigma, c.imagePointSigma, c.leftRightCorrelation,
                            c.covarianceMethod == CALIB_COVARIANCE_JACKKNIFE ? "jackknife" : "analytic");
    if (!sortedRatios.empty())
        std::cout << cv::format("  jackknife / analytic sigma: %.2f .. %.2f (median %.2f)\n", sortedRatios.front(),
                                sortedRatios.back(), sortedRatios[sortedRatios.size() / 2]);
    for (size_t i = 0; i < pairs.size(); ++i)
        std::cout << cv::format("  pair %2d: RMS %.3f / %.3f px, pose fit %.3f px, %d outliers%s\n", pairs[i].pair,
                                c.perViewErrors.at<double>((int)i, 0), c.perViewErrors.at<double>((int)i, 1),
                                c.poseFitRms.at<double>((int)i), c.numOutliers[i], c.suspect[i] ? "  SUSPECT" : "");
    std::cout << "  written to " << out << (report.empty() ? "" : " and " + report) << "\n";
    return 0;
}

}  // namespace su_tool
