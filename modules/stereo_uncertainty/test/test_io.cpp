// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Calibration files (io.hpp): the built-in rig, the files of OpenCV's stereo_calib.cpp and calibration.cpp
// samples, the module's own format, the shipped samples/data files, and every malformed case.
#include "test_precomp.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include <zlib.h>

namespace opencv_test {
namespace {

using namespace cv::stereo_uncertainty;
namespace stdfs = std::filesystem;

// A rotation stored as its rotation vector and turned back into a matrix (cv::Rodrigues twice): the rounding
// of the two conversions, observed 5.4e-16 on Ry(0.1), bounded here by a few tens of ulps of 1. The same bound
// holds for a rotation vector that goes through a 3x3 matrix and back, which is what the module format does
// (PinholeRigModel::write() writes each view's rotation as a 3x3 matrix): observed 1 ulp of 0.1 rad.
const double kRodriguesRoundTripTol = 1e-14;
// Pixels of two models whose parameters differ by kRodriguesRoundTripTol (relative): f = 4167 px/rad times
// 1e-14 rad is 4e-11 px, plus the rounding of ~1e3 px values (1e-13 px); 1e-9 px leaves a factor of 25.
const double kRoundTripPixelTol = 1e-9;

// ---- the paper's rig, written down from the specification (the oracle of the built-in model) -------------

struct RigArrays
{
    Matx33d A;             // camera matrix of both cameras, px
    Matx<double, 1, 5> D;  // distortion of both cameras
    Matx33d R;             // camera 1 -> camera 2
    Vec3d T;               // mm
    Size imageSize;
};

RigArrays paperRigArrays()
{
    RigArrays r;
    const double f = 25.0 / 0.006;  // f = 25 mm on 6 um pixels
    r.A = Matx33d(f, 0, 800, 0, f, 600, 0, 0, 1);
    r.D = Matx<double, 1, 5>(0.1, 0, 0, 0, 0);
    const double a = 0.1;
    r.R = Matx33d(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
    r.T = -(r.R * Vec3d(200, 0, 0));
    r.imageSize = Size(1600, 1200);
    return r;
}

// ---- files -------------------------------------------------------------------------------------------

/** A fresh directory under the system's temporary directory, removed with its contents at the end. */
class TempDir
{
public:
    TempDir()
    {
        std::random_device rd;
        path_ = stdfs::temp_directory_path() / ("su_test_io_" + std::to_string(rd()) + "_" + std::to_string(rd()));
        stdfs::create_directories(path_);
    }
    ~TempDir()
    {
        std::error_code ec;
        stdfs::remove_all(path_, ec);
    }
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    const stdfs::path& path() const { return path_; }
    //! Names of the files in the directory, sorted.
    std::vector<std::string> list() const
    {
        std::vector<std::string> names;
        for (const auto& e : stdfs::directory_iterator(path_))
            names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }

private:
    stdfs::path path_;
};

/** The directory of the shipped sample files: $SU_DATA_DIR (set by ctest), else samples/data found from this
source file's path (the repository layout: modules/stereo_uncertainty/test/test_io.cpp). */
std::string dataDir()
{
    if (const char* env = std::getenv("SU_DATA_DIR"))
        return env;
    return (stdfs::path(__FILE__).parent_path() / ".." / ".." / ".." / "samples" / "data").lexically_normal().string();
}

/** What writeStereoCalibPair() writes besides stereo_calib.cpp's nodes. */
struct PairOptions
{
    bool rectification = true;  //!< false: extrinsics R and T only (for arrays stereoRectify refuses)
    std::function<void(FileStorage&)> intrinsicsExtra, extrinsicsExtra;  //!< more nodes, at the end of each file
};

/** Writes the pair of samples/cpp/stereo_calib.cpp as that program does: intrinsics M1 D1 M2 D2, then
stereoRectify's outputs and extrinsics R T R1 R2 P1 P2 Q. */
void writeStereoCalibPair(const std::string& intrinsics, const std::string& extrinsics, const Mat& M1, const Mat& D1,
                          const Mat& M2, const Mat& D2, const Mat& R, const Mat& T, const Size& imageSize,
                          const PairOptions& options = PairOptions())
{
    FileStorage fs(intrinsics, FileStorage::WRITE);
    ASSERT_TRUE(fs.isOpened());
    fs << "M1" << M1 << "D1" << D1 << "M2" << M2 << "D2" << D2;
    if (options.intrinsicsExtra)
        options.intrinsicsExtra(fs);
    fs.release();
    fs.open(extrinsics, FileStorage::WRITE);
    ASSERT_TRUE(fs.isOpened());
    fs << "R" << R << "T" << T;
    if (options.rectification)
    {
        Mat R1, R2, P1, P2, Q;
        Rect validRoi[2];
        stereoRectify(M1, D1, M2, D2, imageSize, R, T, R1, R2, P1, P2, Q, CALIB_ZERO_DISPARITY, 1, imageSize,
                      &validRoi[0], &validRoi[1]);
        fs << "R1" << R1 << "R2" << R2 << "P1" << P1 << "P2" << P2 << "Q" << Q;
    }
    if (options.extrinsicsExtra)
        options.extrinsicsExtra(fs);
}

void writePaperRigPair(const std::string& intrinsics, const std::string& extrinsics,
                       const PairOptions& options = PairOptions())
{
    const RigArrays r = paperRigArrays();
    writeStereoCalibPair(intrinsics, extrinsics, Mat(r.A), Mat(r.D), Mat(r.A), Mat(r.D), Mat(r.R), Mat(r.T),
                         r.imageSize, options);
}

PairOptions rtOnly()
{
    PairOptions o;
    o.rectification = false;
    return o;
}

/** Writes a YAML file whose top-level nodes are what `write` puts into a cv::FileStorage. */
void writeYaml(const std::string& path, const std::function<void(FileStorage&)>& write)
{
    FileStorage fs(path, FileStorage::WRITE | FileStorage::FORMAT_YAML);
    ASSERT_TRUE(fs.isOpened());
    write(fs);
}

/** Writes the module file of `model` (writeCalibration, no covariances) followed by the top-level nodes
that `extra` writes (YAML). */
void writeModuleYaml(const std::string& path, const Ptr<ImageFormationModel>& model,
                     const std::function<void(FileStorage&)>& extra)
{
    Calibration c;
    c.model = model;
    writeCalibration(path, c);
    FileStorage mem(".yml", FileStorage::WRITE | FileStorage::MEMORY | FileStorage::FORMAT_YAML);
    extra(mem);
    std::string text = mem.releaseAndGetString();
    const size_t body = text.find("---\n");
    ASSERT_NE(body, std::string::npos);
    std::ofstream(path, std::ios::app) << text.substr(body + 4);
}

bool fileContains(const std::string& path, const std::string& what)
{
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str().find(what) != std::string::npos;
}

// ---- comparisons ---------------------------------------------------------------------------------------

/** Same views, image sizes (unless !withImageSize), parameter names and parameters (|a_j - b_j| <= paramTol *
max(1, |b_j|); 0: bit-identical), and every view projects a grid of points over the paper's working volume with
the same status to pixels within pixelTol (0: identical). */
::testing::AssertionResult sameModel(const Ptr<ImageFormationModel>& a, const Ptr<ImageFormationModel>& b,
                                     bool withImageSize = true, double paramTol = 0, double pixelTol = 0)
{
    if (!a || !b)
        return ::testing::AssertionFailure() << "null model";
    if (a->numViews() != b->numViews())
        return ::testing::AssertionFailure() << "numViews " << a->numViews() << " vs " << b->numViews();
    if (a->paramNames() != b->paramNames())
        return ::testing::AssertionFailure() << "paramNames differ";
    Mat ka, kb;
    a->getParams(ka);
    b->getParams(kb);
    for (int j = 0; j < ka.rows; ++j)
        if (!(std::abs(ka.at<double>(j) - kb.at<double>(j)) <= paramTol * std::max(1.0, std::abs(kb.at<double>(j)))))
            return ::testing::AssertionFailure() << "parameter " << a->paramNames()[j] << ": "
                                                 << ka.at<double>(j) << " vs " << kb.at<double>(j);
    for (int v = 0; v < a->numViews(); ++v)
    {
        if (withImageSize && a->imageSize(v) != b->imageSize(v))
            return ::testing::AssertionFailure() << "imageSize of view " << v << ": " << a->imageSize(v) << " vs "
                                                 << b->imageSize(v);
        for (double x = -600; x <= 600; x += 600)
            for (double y = -400; y <= 400; y += 400)
                for (double z = 1000; z <= 3000; z += 1000)
                {
                    Vec2d pa, pb;
                    const int sa = a->projectPoint(v, Vec3d(x, y, z), pa), sb = b->projectPoint(v, Vec3d(x, y, z), pb);
                    if (sa != sb || (sa == STATUS_OK && !(cv::norm(pa - pb, NORM_INF) <= pixelTol)))
                        return ::testing::AssertionFailure() << "view " << v << " point (" << x << "," << y << ","
                                                             << z << "): " << pa << " (" << sa << ") vs " << pb
                                                             << " (" << sb << ")";
                }
    }
    return ::testing::AssertionSuccess();
}

/** sameModel() for a model that went through the module's file format (rotations written as 3x3 matrices). */
::testing::AssertionResult sameModelAfterModuleFile(const Ptr<ImageFormationModel>& a,
                                                    const Ptr<ImageFormationModel>& b)
{
    return sameModel(a, b, true, kRodriguesRoundTripTol, kRoundTripPixelTol);
}

::testing::AssertionResult sameMat(const Mat& a, const Mat& b)
{
    if (a.size() != b.size() || a.type() != b.type())
        return ::testing::AssertionFailure() << "size/type " << a.size() << "/" << a.type() << " vs " << b.size()
                                             << "/" << b.type();
    if (!a.empty() && cv::norm(a, b, NORM_INF) != 0)
        return ::testing::AssertionFailure() << "max difference " << cv::norm(a, b, NORM_INF);
    return ::testing::AssertionSuccess();
}

/** f() throws a cv::Exception of `code` whose message contains every string of `parts`. */
::testing::AssertionResult throwsWith(const std::function<void()>& f, int code, const std::vector<std::string>& parts)
{
    try
    {
        f();
    }
    catch (const cv::Exception& e)
    {
        if (e.code != code)
            return ::testing::AssertionFailure() << "code " << e.code << " instead of " << code << ": " << e.err;
        for (const std::string& p : parts)
            if (e.err.find(p) == std::string::npos)
                return ::testing::AssertionFailure() << "message \"" << e.err << "\" lacks \"" << p << "\"";
        return ::testing::AssertionSuccess();
    }
    catch (const std::exception& e)
    {
        return ::testing::AssertionFailure() << "std::exception: " << e.what();
    }
    return ::testing::AssertionFailure() << "nothing thrown";
}

/** The example calibration uncertainty of samples/data/paper_rig.yml, as standard deviations in paramNames()
order: 0.1% of the focal lengths, 0.5 px on the principal points, 1e-3 on k1, 0.1 mrad on the rotation and
0.1 mm on the translation of view 1 (camera 2 relative to camera 1; view 0 is the world frame), 0 elsewhere. */
Mat paperRigExampleStdDeviations(const Ptr<ImageFormationModel>& model)
{
    const std::vector<String> names = model->paramNames();
    Mat k;
    model->getParams(k);
    Mat sd = Mat::zeros((int)names.size(), 1, CV_64F);
    for (int j = 0; j < sd.rows; ++j)
    {
        const String& n = names[j];
        const String entry = n.substr(n.find('.') + 1);
        if (entry == "fx" || entry == "fy")
            sd.at<double>(j) = 0.001 * k.at<double>(j);
        else if (entry == "cx" || entry == "cy")
            sd.at<double>(j) = 0.5;
        else if (entry == "k1")
            sd.at<double>(j) = 1e-3;
        else if (n == "view1.rx" || n == "view1.ry" || n == "view1.rz")
            sd.at<double>(j) = 1e-4;
        else if (n == "view1.tx" || n == "view1.ty" || n == "view1.tz")
            sd.at<double>(j) = 0.1;
    }
    return sd;
}

Mat squares(const Mat& sd)
{
    return Mat::diag(sd.mul(sd));
}

// ---- the built-in models -------------------------------------------------------------------------------

TEST(StereoUncertainty_IO, builtinPaperRigNumbers)
{
    const RigArrays r = paperRigArrays();
    const Ptr<ImageFormationModel> m = builtinModel("paper-rig");
    const Ptr<PinholeRigModel> rig = m.dynamicCast<PinholeRigModel>();
    ASSERT_TRUE(rig);
    ASSERT_EQ(rig->numViews(), 2);
    EXPECT_EQ(rig->numParams(), 2 * (5 + 5 + 6));
    for (int v = 0; v < 2; ++v)
    {
        EXPECT_EQ(rig->imageSize(v), Size(1600, 1200));
        EXPECT_TRUE(sameMat(rig->cameraMatrix(v), Mat(r.A))) << "view " << v;
        EXPECT_EQ(rig->cameraMatrix(v).at<double>(0, 0), 25.0 / 0.006);
        EXPECT_TRUE(sameMat(rig->distCoeffs(v), Mat(r.D))) << "view " << v;
    }
    Mat R0, t0, R1, t1;
    rig->getPose(0, R0, t0);
    rig->getPose(1, R1, t1);
    EXPECT_TRUE(sameMat(R0, Mat::eye(3, 3, CV_64F)));
    EXPECT_TRUE(sameMat(t0, Mat::zeros(3, 1, CV_64F)));
    EXPECT_LE(cv::norm(R1, Mat(r.R), NORM_INF), kRodriguesRoundTripTol);
    // T = -R (200, 0, 0): 200 mm times the rotation's rounding.
    EXPECT_LE(cv::norm(t1, Mat(r.T), NORM_INF), 200 * kRodriguesRoundTripTol);
    // Camera 2's centre -R^T t is (200, 0, 0) mm and its optical axis R^T e_z = (-sin 0.1, 0, cos 0.1) turns
    // toward camera 1: the ray of its principal point.
    Ray ray;
    ASSERT_EQ(rig->backprojectPoint(1, Vec2d(800, 600), ray), STATUS_OK);
    EXPECT_LE(cv::norm(ray.c - Vec3d(200, 0, 0), NORM_INF), 200 * kRodriguesRoundTripTol);
    EXPECT_LE(cv::norm(ray.v - Vec3d(-std::sin(0.1), 0, std::cos(0.1)), NORM_INF), kRodriguesRoundTripTol);

    const Calibration c = readCalibration("paper-rig");
    EXPECT_TRUE(sameModel(c.model, m));
    EXPECT_TRUE(c.paramCovariance.empty());
    EXPECT_TRUE(c.imagePointCovariance.empty());
    EXPECT_TRUE(sameModel(readModel("paper-rig"), m));
    const std::vector<String> names = builtinModelNames();
    EXPECT_NE(std::find(names.begin(), names.end(), "paper-rig"), names.end());
    for (const String& n : names)
        EXPECT_TRUE(builtinModel(n)) << n;
}

TEST(StereoUncertainty_IO, unknownBuiltinNameListsAcceptedNames)
{
    EXPECT_TRUE(throwsWith([] { builtinModel("paper-rgi"); }, Error::StsBadArg, {"'paper-rgi'", "paper-rig"}));
}

// ---- OpenCV's calibration samples -------------------------------------------------------------------------

TEST(StereoUncertainty_IO, stereoCalibPairRoundTrip)
{
    TempDir dir;
    const std::string in = dir.file("intrinsics.yml"), ex = dir.file("extrinsics.yml");
    writePaperRigPair(in, ex);
    const Calibration c = readCalibration(in + "," + ex);
    // stereo_calib.cpp writes no image size: the model's is empty, everything else is the built-in rig.
    EXPECT_TRUE(sameModel(c.model, builtinModel("paper-rig"), false));
    EXPECT_EQ(c.model->imageSize(0), Size());
    EXPECT_EQ(c.model->imageSize(1), Size());
    EXPECT_TRUE(c.paramCovariance.empty());
    EXPECT_TRUE(c.imagePointCovariance.empty());
    // Spaces around the names are ignored, and the nodes may sit in either file.
    EXPECT_TRUE(sameModel(readModel(" " + in + " , " + ex + " "), c.model));
    EXPECT_TRUE(sameModel(readModel(ex + "," + in), c.model));
}

TEST(StereoUncertainty_IO, stereoCalibImageSizeNodes)
{
    TempDir dir;
    const std::string in = dir.file("intrinsics.yml"), ex = dir.file("extrinsics.yml");
    PairOptions widthHeight;
    widthHeight.intrinsicsExtra = [](FileStorage& fs) { fs << "image_width" << 1600 << "image_height" << 1200; };
    writePaperRigPair(in, ex, widthHeight);
    EXPECT_TRUE(sameModel(readModel(in + "," + ex), builtinModel("paper-rig")));
    PairOptions sizeNode;  // a cv::Size, [width, height], in the other file
    sizeNode.extrinsicsExtra = [](FileStorage& fs) { fs << "imageSize" << Size(1600, 1200); };
    writePaperRigPair(in, ex, sizeNode);
    EXPECT_TRUE(sameModel(readModel(in + "," + ex), builtinModel("paper-rig")));
}

TEST(StereoUncertainty_IO, stereoCalibNodesInOneFile)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string all = dir.file("stereo.yml");
    writeYaml(all, [&](FileStorage& fs) {
        fs << "M1" << Mat(r.A) << "D1" << Mat(r.D) << "M2" << Mat(r.A) << "D2" << Mat(r.D) << "R" << Mat(r.R)
           << "T" << Mat(r.T) << "image_width" << 1600 << "image_height" << 1200;
    });
    EXPECT_TRUE(sameModel(readModel(all), builtinModel("paper-rig")));
}

TEST(StereoUncertainty_IO, distortionRowOrColumnOfEachValidLength)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string in = dir.file("intrinsics.yml"), ex = dir.file("extrinsics.yml");
    for (int n : {4, 5, 8, 12, 14})
        for (bool row : {true, false})
        {
            // Small distinct coefficients, so that a misplaced one shows (the tilt angles tau are rad).
            Mat D(1, n, CV_64F);
            for (int j = 0; j < n; ++j)
                D.at<double>(j) = (j % 2 ? -1 : 1) * 1e-3 * (j + 1);
            const Mat Dfile = row ? D : Mat(D.t());
            writeStereoCalibPair(in, ex, Mat(r.A), Dfile, Mat(r.A), Dfile * 0.5, Mat(r.R), Mat(r.T), r.imageSize);
            const Ptr<PinholeRigModel> m = readModel(in + "," + ex).dynamicCast<PinholeRigModel>();
            ASSERT_TRUE(m);
            EXPECT_TRUE(sameMat(m->distCoeffs(0), D)) << n << (row ? " row" : " column");
            EXPECT_TRUE(sameMat(m->distCoeffs(1), D * 0.5)) << n << (row ? " row" : " column");
            EXPECT_EQ(m->numParams(), 2 * (5 + n + 6));
        }
}

TEST(StereoUncertainty_IO, singleCameraOfCalibrationCpp)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string file = dir.file("camera.yml");
    // The nodes samples/cpp/calibration.cpp writes (distortion as the 5x1 column calibrateCamera returns).
    writeYaml(file, [&](FileStorage& fs) {
        fs << "calibration_time" << "Thu Jan  1 00:00:00 2026" << "nframes" << 10 << "image_width" << 1600
           << "image_height" << 1200 << "board_width" << 9 << "board_height" << 6 << "square_size" << 25.0
           << "flags" << 0 << "camera_matrix" << Mat(r.A) << "distortion_coefficients" << Mat(r.D.t())
           << "avg_reprojection_error" << 0.2 << "per_view_reprojection_errors" << Mat::ones(10, 1, CV_32F);
    });
    const Ptr<ImageFormationModel> m = readModel(file);
    ASSERT_EQ(m->numViews(), 1);
    EXPECT_EQ(m->imageSize(0), Size(1600, 1200));
    // The one view is camera 1 of the paper's rig (identity pose): the same parameters and pixels.
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    Mat k, kRig;
    m->getParams(k);
    rig->getParams(kRig);
    ASSERT_EQ(k.rows, 16);
    EXPECT_TRUE(sameMat(k, kRig.rowRange(0, 16)));
    for (const Vec3d& X : {Vec3d(0, 0, 2500), Vec3d(-500, 300, 1000), Vec3d(600, -400, 3000)})
    {
        Vec2d p, pRig;
        ASSERT_EQ(m->projectPoint(0, X, p), STATUS_OK);
        ASSERT_EQ(rig->projectPoint(0, X, pRig), STATUS_OK);
        EXPECT_EQ(p, pRig) << X;
    }
}

// ---- formats --------------------------------------------------------------------------------------------

TEST(StereoUncertainty_IO, handWrittenYamlWithoutDirective)
{
    // cv::FileStorage needs a first line "%YAML:1.0" to recognize YAML; a hand-written file without it (and
    // with a comment, a byte order mark, plain sequences for the vectors) is read as YAML all the same.
    TempDir dir;
    const std::string file = dir.file("camera.yaml");
    std::ofstream(file) << "\xEF\xBB\xBF# camera 1 of the paper's rig\n"
                           "image_width: 1600\nimage_height: 1200\n"
                           "camera_matrix: !!opencv-matrix\n"
                           "  rows: 3\n  cols: 3\n  dt: d\n"
                           "  data: [ 4.1666666666666670e+03, 0., 800.,\n"
                           "          0., 4.1666666666666670e+03, 600., 0., 0., 1. ]\n"
                           "distortion_coefficients: [ 0.1, 0, 0, 0, 0 ]\n";
    const Ptr<ImageFormationModel> m = readModel(file);
    Mat k, kRig;
    m->getParams(k);
    builtinModel("paper-rig")->getParams(kRig);
    EXPECT_TRUE(sameMat(k, kRig.rowRange(0, 16)));
    EXPECT_EQ(m->imageSize(0), Size(1600, 1200));
}

TEST(StereoUncertainty_IO, yamlXmlJsonAlike)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    for (const std::string& ext : std::vector<std::string>{".yml", ".yaml", ".xml", ".json"})
    {
        const std::string in = dir.file("intrinsics" + ext), ex = dir.file("extrinsics" + ext);
        writePaperRigPair(in, ex);
        EXPECT_TRUE(sameModel(readModel(in + "," + ex), rig, false)) << ext;

        Calibration c;
        c.model = rig;
        c.paramCovariance = squares(paperRigExampleStdDeviations(rig));
        c.imagePointCovariance = Mat::eye(4, 4, CV_64F) * 0.09;
        const std::string own = dir.file("rig" + ext);
        writeCalibration(own, c);
        const Calibration back = readCalibration(own);
        EXPECT_TRUE(sameModelAfterModuleFile(back.model, rig)) << ext;
        EXPECT_TRUE(sameMat(back.paramCovariance, c.paramCovariance)) << ext;
        EXPECT_TRUE(sameMat(back.imagePointCovariance, c.imagePointCovariance)) << ext;
    }
}

// ---- the shipped sample files ---------------------------------------------------------------------------

TEST(StereoUncertainty_IO, shippedSampleDataEqualsBuiltin)
{
    const std::string dir = dataDir();
    const std::string in = dir + "/paper_rig_intrinsics.yml", ex = dir + "/paper_rig_extrinsics.yml";
    const std::string own = dir + "/paper_rig.yml";
    ASSERT_TRUE(stdfs::is_regular_file(in)) << in << " (SU_DATA_DIR=" << (std::getenv("SU_DATA_DIR") ? "set" : "unset")
                                         << ")";
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");

    const Calibration pair = readCalibration(in + "," + ex);
    EXPECT_TRUE(sameModel(pair.model, rig));
    EXPECT_TRUE(pair.paramCovariance.empty());
    EXPECT_TRUE(pair.imagePointCovariance.empty());
    // The extrinsics file is the complete stereo_calib.cpp output (the rectification nodes too).
    FileStorage exfs(ex, FileStorage::READ);
    for (const char* node : {"R", "T", "R1", "R2", "P1", "P2", "Q"})
        EXPECT_FALSE(exfs[node].isNone()) << node;

    const Calibration c = readCalibration(own);
    EXPECT_TRUE(sameModelAfterModuleFile(c.model, rig));
    EXPECT_TRUE(sameMat(c.paramCovariance, squares(paperRigExampleStdDeviations(rig))));
    EXPECT_TRUE(sameMat(c.imagePointCovariance, Mat::eye(4, 4, CV_64F)));  // image_point_sigma 1 px
}

/** Writes samples/data/paper_rig{_intrinsics,_extrinsics,}.yml from the built-in model. Run on purpose only:
opencv_test_stereo_uncertainty --gtest_also_run_disabled_tests --gtest_filter='*DISABLED_writeSampleData'
with SU_DATA_DIR set to the samples/data directory of the source tree. */
TEST(StereoUncertainty_IO, DISABLED_writeSampleData)
{
    const std::string dir = dataDir();
    const Ptr<PinholeRigModel> rig = builtinModel("paper-rig").dynamicCast<PinholeRigModel>();
    ASSERT_TRUE(rig);
    const RigArrays r = paperRigArrays();  // R and T exactly as the built-in model is made from them
    const std::string in = dir + "/paper_rig_intrinsics.yml", ex = dir + "/paper_rig_extrinsics.yml";
    // stereo_calib.cpp writes no image size; readCalibration() takes these nodes when present.
    PairOptions withSize;
    withSize.intrinsicsExtra = [&](FileStorage& fs) {
        fs << "image_width" << rig->imageSize(0).width << "image_height" << rig->imageSize(0).height;
    };
    writeStereoCalibPair(in, ex, rig->cameraMatrix(0), rig->distCoeffs(0), rig->cameraMatrix(1), rig->distCoeffs(1),
                         Mat(r.R), Mat(r.T), rig->imageSize(0), withSize);
    Calibration c;
    c.model = rig;
    c.paramCovariance = squares(paperRigExampleStdDeviations(rig));
    c.imagePointCovariance = Mat::eye(4, 4, CV_64F);
    writeCalibration(dir + "/paper_rig.yml", c);
    EXPECT_TRUE(sameModel(readModel(in + "," + ex), rig));
    EXPECT_TRUE(fileContains(dir + "/paper_rig.yml", "calibration_std_deviations"));
}

// ---- the module's own format ------------------------------------------------------------------------------

TEST(StereoUncertainty_IO, writeReadRoundTripFullCovariances)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const int np = rig->numParams();
    RNG rng(20181206);
    Mat G(np, np, CV_64F), H(4, 4, CV_64F);
    rng.fill(G, RNG::UNIFORM, -1, 1);
    rng.fill(H, RNG::UNIFORM, -1, 1);
    Calibration c;
    c.model = rig;
    c.paramCovariance = G * G.t() * 1e-4;                         // symmetric PSD, not diagonal
    c.imagePointCovariance = H * H.t() + Mat::eye(4, 4, CV_64F);  // SPD, not a multiple of I
    for (const std::string& ext : std::vector<std::string>{".yml", ".xml", ".json"})
    {
        const std::string file = dir.file("full" + ext);
        writeCalibration(file, c);
        EXPECT_TRUE(fileContains(file, "calibration_covariance")) << ext;
        EXPECT_TRUE(fileContains(file, "image_point_covariance")) << ext;
        const Calibration back = readCalibration(file);
        EXPECT_TRUE(sameModelAfterModuleFile(back.model, rig)) << ext;
        EXPECT_TRUE(sameMat(back.paramCovariance, c.paramCovariance)) << ext;
        EXPECT_TRUE(sameMat(back.imagePointCovariance, c.imagePointCovariance)) << ext;
    }
}

TEST(StereoUncertainty_IO, writeReadRoundTripDiagonalCovariances)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    Calibration c;
    c.model = rig;
    c.paramCovariance = squares(paperRigExampleStdDeviations(rig));
    c.imagePointCovariance = Mat::eye(4, 4, CV_64F) * (0.3 * 0.3);
    const std::string file = dir.file("diag.yml");
    writeCalibration(file, c);
    EXPECT_TRUE(fileContains(file, "calibration_std_deviations"));
    EXPECT_TRUE(fileContains(file, "param_names"));
    EXPECT_TRUE(fileContains(file, "image_point_sigma"));
    EXPECT_FALSE(fileContains(file, "calibration_covariance"));
    EXPECT_FALSE(fileContains(file, "image_point_covariance"));
    const Calibration back = readCalibration(file);
    EXPECT_TRUE(sameModelAfterModuleFile(back.model, rig));
    EXPECT_TRUE(sameMat(back.paramCovariance, c.paramCovariance));
    EXPECT_TRUE(sameMat(back.imagePointCovariance, c.imagePointCovariance));

    // A variance that is not the square of its rounded square root (0.01: sqrt gives 0.1, whose square is
    // 0.010000000000000002) is written as the full matrix, so that the round trip stays exact.
    c.imagePointCovariance = Mat::eye(4, 4, CV_64F) * 0.01;
    writeCalibration(file, c);
    EXPECT_TRUE(fileContains(file, "image_point_covariance"));
    EXPECT_TRUE(sameMat(readCalibration(file).imagePointCovariance, c.imagePointCovariance));
    // No covariance: none written, none read.
    Calibration modelOnly;
    modelOnly.model = rig;
    writeCalibration(file, modelOnly);
    EXPECT_FALSE(fileContains(file, "param_names"));
    const Calibration bare = readCalibration(file);
    EXPECT_TRUE(sameModelAfterModuleFile(bare.model, rig));
    EXPECT_TRUE(bare.paramCovariance.empty());
    EXPECT_TRUE(bare.imagePointCovariance.empty());
}

TEST(StereoUncertainty_IO, calibrationStdDeviationsNode)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const Mat sd = paperRigExampleStdDeviations(rig);
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) {
        fs << "calibration_std_deviations" << Mat(sd.t()) << "image_point_sigma" << 2;  // a row, an integer sigma
    });
    const Calibration c = readCalibration(file);
    EXPECT_TRUE(sameMat(c.paramCovariance, squares(sd)));
    EXPECT_TRUE(sameMat(c.imagePointCovariance, Mat::eye(4, 4, CV_64F) * 4));
}

TEST(StereoUncertainty_IO, intrinsicsAndExtrinsicsStdDeviationsMapOntoParams)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::vector<String> names = rig->paramNames();
    // calibrateCameraExtended's order: fx fy cx cy k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4 taux tauy; the views have
    // 5 coefficients (k1 k2 p1 p2 k3), so entries 9..17 must be 0.
    const char* order[18] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3",
                             "k4", "k5", "k6", "s1", "s2", "s3", "s4", "taux", "tauy"};
    std::vector<Mat> intr(2), extr(2);
    for (int v = 0; v < 2; ++v)
    {
        intr[v] = Mat::zeros(18, 1, CV_64F);
        for (int j = 0; j < 9; ++j)
            intr[v].at<double>(j) = (v + 1) * 0.01 * (j + 1);
        extr[v] = Mat::zeros(6, 1, CV_64F);
        for (int j = 0; j < 6; ++j)
            extr[v].at<double>(j) = (v + 1) * 1e-3 * (j + 1);
    }
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) {
        fs << "intrinsics_std_deviations" << "[" << intr[0] << intr[1] << "]";
        fs << "extrinsics_std_deviations" << "[" << extr[0] << extr[1] << "]";
    });
    const Mat C = readCalibration(file).paramCovariance;
    ASSERT_EQ(C.size(), Size(32, 32));
    Mat expected = Mat::zeros(32, 1, CV_64F);
    const char* pose[6] = {"rx", "ry", "rz", "tx", "ty", "tz"};
    for (int v = 0; v < 2; ++v)
    {
        auto index = [&](const std::string& n) {
            const std::string name = "view" + std::to_string(v) + "." + n;
            const auto it = std::find(names.begin(), names.end(), name);
            return it == names.end() ? -1 : int(it - names.begin());
        };
        for (int j = 0; j < 9; ++j)
        {
            ASSERT_GE(index(order[j]), 0) << order[j];
            expected.at<double>(index(order[j])) = intr[v].at<double>(j);
        }
        for (int j = 0; j < 6; ++j)
            expected.at<double>(index(pose[j])) = extr[v].at<double>(j);
        ASSERT_GE(index("skew"), 0);
        EXPECT_EQ(C.at<double>(index("skew"), index("skew")), 0.0);  // the skew gets 0
    }
    EXPECT_TRUE(sameMat(C, squares(expected)));
}

TEST(StereoUncertainty_IO, intrinsicsStdDeviationsAlone)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    Mat intr = Mat::zeros(18, 1, CV_64F);
    intr.at<double>(0) = 4.0;  // fx
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) {
        fs << "intrinsics_std_deviations" << "[" << intr << intr << "]";
    });
    const Mat C = readCalibration(file).paramCovariance;
    ASSERT_EQ(C.size(), Size(32, 32));
    const std::vector<String> names = rig->paramNames();
    const int fx0 = int(std::find(names.begin(), names.end(), "view0.fx") - names.begin());
    const int fx1 = int(std::find(names.begin(), names.end(), "view1.fx") - names.begin());
    ASSERT_LT(fx1, 32);
    EXPECT_EQ(cv::countNonZero(C), 2);  // the two fx, and nothing for the poses
    EXPECT_EQ(C.at<double>(fx0, fx0), 16.0);
    EXPECT_EQ(C.at<double>(fx1, fx1), 16.0);
}

// ---- writing failures -------------------------------------------------------------------------------------

TEST(StereoUncertainty_IO, writeIntoMissingDirectoryThrowsAndLeavesNoFile)
{
    TempDir dir;
    const std::string file = dir.file("missing/rig.yml");
    Calibration c;
    c.model = builtinModel("paper-rig");
    EXPECT_TRUE(throwsWith([&] { writeCalibration(file, c); }, Error::StsError, {file, "cannot create"}));
    EXPECT_FALSE(stdfs::exists(file));
    EXPECT_TRUE(dir.list().empty());
}

TEST(StereoUncertainty_IO, writeFailingAtRenameLeavesNoTemporaryFile)
{
    TempDir dir;
    // The target is a non-empty directory: the temporary file is written, the rename onto it fails.
    const std::string target = dir.file("rig.yml");
    stdfs::create_directories(stdfs::path(target) / "keep");
    Calibration c;
    c.model = builtinModel("paper-rig");
    EXPECT_TRUE(throwsWith([&] { writeCalibration(target, c); }, Error::StsError, {target}));
    EXPECT_EQ(dir.list(), std::vector<std::string>{"rig.yml"});
    EXPECT_TRUE(stdfs::is_directory(stdfs::path(target) / "keep"));
}

TEST(StereoUncertainty_IO, writeReplacesAnExistingFileWhole)
{
    TempDir dir;
    const std::string file = dir.file("rig.yml");
    std::ofstream(file) << "old contents\n";
    Calibration c;
    c.model = builtinModel("paper-rig");
    writeCalibration(file, c);
    EXPECT_EQ(dir.list(), std::vector<std::string>{"rig.yml"});
    EXPECT_FALSE(fileContains(file, "old contents"));
    EXPECT_TRUE(sameModelAfterModuleFile(readModel(file), c.model));
}

TEST(StereoUncertainty_IO, writeRejectsUnknownExtension)
{
    TempDir dir;
    Calibration c;
    c.model = builtinModel("paper-rig");
    EXPECT_TRUE(throwsWith([&] { writeCalibration(dir.file("rig.txt"), c); }, Error::StsBadArg,
                           {"rig.txt", ".yml, .yaml, .xml or .json"}));
    EXPECT_TRUE(dir.list().empty());
}

TEST(StereoUncertainty_IO, writeRejectsEmptyModel)
{
    TempDir dir;
    EXPECT_TRUE(throwsWith([&] { writeCalibration(dir.file("rig.yml"), Calibration()); }, Error::StsBadArg,
                           {"calibration.model"}));
    EXPECT_TRUE(dir.list().empty());
}

TEST(StereoUncertainty_IO, writeRejectsCovarianceOfWrongSize)
{
    TempDir dir;
    Calibration c;
    c.model = builtinModel("paper-rig");
    c.paramCovariance = Mat::eye(31, 31, CV_64F);
    EXPECT_TRUE(throwsWith([&] { writeCalibration(dir.file("rig.yml"), c); }, Error::StsBadArg,
                           {"calibration.paramCovariance", "32x32"}));
    c.paramCovariance = Mat();
    c.imagePointCovariance = Mat::eye(2, 2, CV_64F);
    EXPECT_TRUE(throwsWith([&] { writeCalibration(dir.file("rig.yml"), c); }, Error::StsBadArg,
                           {"calibration.imagePointCovariance", "4x4"}));
    EXPECT_TRUE(dir.list().empty());
}

// ---- reading failures: each names the file and the node ---------------------------------------------------

TEST(StereoUncertainty_IO, missingFile)
{
    TempDir dir;
    const std::string file = dir.file("nope.yml");
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsObjectNotFound,
                           {file + ": no such file, and not a built-in model name (paper-rig"}));
    const std::string in = dir.file("intrinsics.yml"), ex = dir.file("extrinsics.yml");
    writePaperRigPair(in, ex);
    EXPECT_TRUE(throwsWith([&] { readCalibration(in + "," + file); }, Error::StsObjectNotFound,
                           {file + ": cannot open the file"}));
}

TEST(StereoUncertainty_IO, malformedSourceList)
{
    EXPECT_TRUE(throwsWith([] { readCalibration("a.yml,b.yml,c.yml"); }, Error::StsBadArg,
                           {"'a.yml,b.yml,c.yml'", "two files separated by one comma"}));
}

TEST(StereoUncertainty_IO, notXmlYamlOrJson)
{
    TempDir dir;
    const std::string file = dir.file("bad.yml");
    std::ofstream(file) << "%YAML:1.0\n---\nM1: [1, 2\nfoo: {\n";
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": not a valid XML, YAML or JSON file"}));
}

/** Each text of `cases` written to `file` is refused by readCalibration() (StsParseError naming the file, `what`
and the case's reason) and by readParamCovariance() (the reason) before it reaches OpenCV's parser. */
void expectRefusedBeforeTheParser(const std::string& file, const std::vector<std::pair<std::string, std::string>>& cases,
                                  const std::string& what)
{
    for (const auto& c : cases)
    {
        std::ofstream(file, std::ios::binary) << c.first;
        EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError, {file + ": " + what, c.second}))
            << c.second;
        EXPECT_TRUE(throwsWith([&] { readParamCovariance(file, builtinModel("paper-rig")); }, Error::StsParseError,
                               {c.second}))
            << c.second;
    }
}

TEST(StereoUncertainty_IO, yamlThatHangsOpenCvsParserIsRefused)
{
    // OpenCV 4.6's YAML parser loops forever when a document ends early and a '-' that does not begin "---"
    // follows (the first two were found by test/fuzz.sh); each is refused before it reaches the parser.
    TempDir dir;
    const std::string file = dir.file("hang.yml");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {std::string("%YAM\xd0L:1.0\n---\x82%YAML:1.0\n-\xff--e#\nrscopr"), "line 2 has content after '---'"},
        {std::string("---L:0\n-\xff--\nr"), "line 1 has content after '---'"},
        {"%YAML:1.0\na: 1\n...\n-x\nr\n", "line 4: content after the end of the YAML document"},
        {"%YAML:1.0\n---\n{a: 1}\n-x--\nr\n", "line 3: a top-level collection in flow style"},
        {"%YAML:1.0\n---\n  a: 1\n-x--\nr\n", "line 3: the top-level collection must start in the first column"},
        {"%YAML:1.0\n---\n\ra: 1\n  b: 2\n-x--\nr\n", "line 3 has a carriage return that does not end the line"},
        {std::string("a: 1\n\0  b: 2\n-x--\nr\n", 19), "a NUL byte"},
        {"%YAML:1.0\na: 1\n---\nb: 2\n", "line 3: a second YAML document"},
    };
    expectRefusedBeforeTheParser(file, cases, "not a YAML file cv::FileStorage can read");
    // What cv::FileStorage writes and what people add by hand still reads: a comment after "---", an explicit
    // end of the document, Windows line ends.
    const std::string in = dir.file("intrinsics.yml"), ex = dir.file("extrinsics.yml");
    writePaperRigPair(in, ex);
    std::stringstream text;
    text << std::ifstream(in).rdbuf();
    std::string edited = text.str();
    edited.replace(edited.find("---"), 3, "--- # the paper's rig\r");
    std::ofstream(in, std::ios::binary) << edited << "...\r\n";
    EXPECT_TRUE(sameModel(readModel(in + "," + ex), builtinModel("paper-rig"), false));
}

TEST(StereoUncertainty_IO, xmlThatCrashesOpenCvsParserIsRefused)
{
    // OpenCV 4.6's XML parser dereferences a null pointer when an attribute's '=' is followed only by white space to
    // the end of the text, or to a NUL byte that ends its line (the first found by test/fuzz.sh from the XML seeds:
    // fuzz/regressions/calibration/xml_attribute_equals_at_end_of_file). Each is refused before the parser, naming
    // the line; each crashed the reader before the check.
    TempDir dir;
    const std::string file = dir.file("crash.xml");
    const std::string head = "<?xml version=\"1.0\"?>\n<opencv_storage>\n<M1 type_id=";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"<?xml version=", "line 1: the file ends after an attribute's '='"},
        {head, "line 3: the file ends after an attribute's '='"},
        {head + " \t\r\n\n", "line 3: the file ends after an attribute's '='"},
        {head + std::string("\n\0\n", 3), "a NUL byte"},
    };
    expectRefusedBeforeTheParser(file, cases, "not an XML file cv::FileStorage can read");
    // What cv::FileStorage writes still reads.
    const std::string xml = dir.file("rig.xml");
    const Calibration yml = readCalibration(su_test::dataPath("paper_rig.yml"));
    writeCalibration(xml, yml);
    EXPECT_TRUE(sameModel(readCalibration(xml).model, yml.model, false));
}

/** Writes `text` gzip-compressed, as cv::FileStorage writes a "*.gz" file. */
void writeGzip(const std::string& path, const std::string& text)
{
    gzFile gz = gzopen(path.c_str(), "wb");
    ASSERT_TRUE(gz != nullptr);
    ASSERT_EQ(gzwrite(gz, text.data(), (unsigned)text.size()), (int)text.size());
    ASSERT_EQ(gzclose(gz), Z_OK);
}

TEST(StereoUncertainty_IO, gzipFileIsCheckedAsTheParserWillReadIt)
{
    // cv::FileStorage inflates a "*.gz" (or "*.gz<level>") file before its parser: a compressed text that would
    // send the parser into its endless loop must be refused too, and what FileStorage writes must still read.
    TempDir dir;
    for (const char* name : {"hang.yml.gz", "hang.gz", "hang.yml.gz9"})
    {
        const std::string file = dir.file(name);
        writeGzip(file, "%YAML:1.0\na: 1\n...\n-x\nr\n");
        EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                               {file + ": not a YAML file cv::FileStorage can read",
                                "line 4: content after the end of the YAML document"}))
            << name;
        EXPECT_TRUE(throwsWith([&] { readParamCovariance(file, builtinModel("paper-rig")); }, Error::StsParseError,
                               {"line 4: content after the end of the YAML document"}))
            << name;
    }
    // The stereo_calib pair compressed by cv::FileStorage itself, and by hand without the "%YAML" line.
    const std::string in = dir.file("intrinsics.yml.gz"), ex = dir.file("extrinsics.yml.gz");
    writePaperRigPair(in, ex);
    EXPECT_TRUE(sameModel(readModel(in + "," + ex), builtinModel("paper-rig"), false));
    const std::string plainIn = dir.file("intrinsics.yml"), plainEx = dir.file("extrinsics.yml");
    writePaperRigPair(plainIn, plainEx);
    std::stringstream text;
    text << std::ifstream(plainIn).rdbuf();
    const std::string bare = dir.file("bare.yml.gz");
    writeGzip(bare, text.str().substr(text.str().find('\n') + 1));  // from "---" on
    EXPECT_TRUE(sameModel(readModel(bare + "," + plainEx), builtinModel("paper-rig"), false));
    // A truncated archive is a parse error naming the file, not a crash or a half-read model.
    std::stringstream gz;
    gz << std::ifstream(in, std::ios::binary).rdbuf();
    const std::string cut = dir.file("cut.yml.gz");
    std::ofstream(cut, std::ios::binary) << gz.str().substr(0, gz.str().size() / 2);
    EXPECT_TRUE(throwsWith([&] { readModel(cut + "," + ex); }, Error::StsParseError,
                           {cut + ": not a valid gzip file (zlib: unexpected end of file)"}));
}

TEST(StereoUncertainty_IO, emptyFile)
{
    TempDir dir;
    const std::string file = dir.file("empty.yml");
    std::ofstream(file) << "\n  \n";
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError, {file + ": the file is empty"}));
}

TEST(StereoUncertainty_IO, notACalibrationFile)
{
    TempDir dir;
    const std::string file = dir.file("other.yml");
    writeYaml(file, [](FileStorage& fs) { fs << "something" << 1; });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": not a calibration file", "'model'", "'M1'", "'camera_matrix'"}));
}

TEST(StereoUncertainty_IO, missingNode)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string in = dir.file("intrinsics.yml"), ex = dir.file("extrinsics.yml");
    writePaperRigPair(in, ex);
    writeYaml(ex, [&](FileStorage& fs) { fs << "R" << Mat(r.R); });
    EXPECT_TRUE(throwsWith([&] { readCalibration(in + "," + ex); }, Error::StsParseError,
                           {ex + ": missing node 'T' (expected a 3x1 CV_64F translation)"}));
    // The intrinsics file alone: its R is missing, and the message says how to give the pair.
    EXPECT_TRUE(throwsWith([&] { readCalibration(in); }, Error::StsParseError,
                           {in + ": missing node 'R' (expected a 3x3 CV_64F rotation matrix)",
                            "\"intrinsics.yml,extrinsics.yml\""}));
}

TEST(StereoUncertainty_IO, wrongShape)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string in = dir.file("intrinsics.yml"), ex = dir.file("extrinsics.yml");
    writePaperRigPair(in, ex);
    writeYaml(ex, [&](FileStorage& fs) { fs << "R" << Mat(r.R) << "T" << Mat::zeros(2, 1, CV_64F); });
    try
    {
        readCalibration(in + "," + ex);
        ADD_FAILURE() << "nothing thrown";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsParseError);
        EXPECT_EQ(e.err, ex + ": node 'T' must be a 3x1 or 1x3 CV_64F matrix, got 2x1 CV_64F");
    }
}

TEST(StereoUncertainty_IO, wrongTypeString)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string file = dir.file("stereo.yml");
    writeYaml(file, [&](FileStorage& fs) {
        fs << "M1" << "identity" << "D1" << Mat(r.D) << "M2" << Mat(r.A) << "D2" << Mat(r.D) << "R" << Mat(r.R)
           << "T" << Mat(r.T);
    });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": node 'M1' must be a 3x3 CV_64F matrix, got the string \"identity\""}));
}

TEST(StereoUncertainty_IO, wrongTypeIntegerMatrix)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string file = dir.file("stereo.yml");
    writeYaml(file, [&](FileStorage& fs) {
        fs << "M1" << Mat(r.A) << "D1" << Mat(r.D) << "M2" << Mat(r.A) << "D2" << Mat(r.D) << "R" << Mat(r.R)
           << "T" << Mat::zeros(3, 1, CV_32S);
    });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": node 'T' must be a 3x1 or 1x3 CV_64F matrix, got 3x1 CV_32S"}));
}

TEST(StereoUncertainty_IO, invalidDistortionLength)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string in = dir.file("intrinsics.yml"), ex = dir.file("extrinsics.yml");
    for (int n : {1, 3, 6, 7, 13, 15})
    {
        writeStereoCalibPair(in, ex, Mat(r.A), Mat(r.D), Mat(r.A), Mat::zeros(1, n, CV_64F), Mat(r.R), Mat(r.T),
                             r.imageSize, rtOnly());
        EXPECT_TRUE(throwsWith([&] { readCalibration(in + "," + ex); }, Error::StsParseError,
                               {in + ": node 'D2' must be a 1xN or Nx1 CV_64F matrix with N = 4, 5, 8, 12 or 14",
                                cv::format("got 1x%d CV_64F", n)}))
            << n;
    }
    // A matrix that is not a vector.
    writeStereoCalibPair(in, ex, Mat(r.A), Mat::zeros(2, 4, CV_64F), Mat(r.A), Mat(r.D), Mat(r.R), Mat(r.T),
                         r.imageSize, rtOnly());
    EXPECT_TRUE(throwsWith([&] { readCalibration(in + "," + ex); }, Error::StsParseError,
                           {in + ": node 'D1'", "got 2x4 CV_64F"}));
}

TEST(StereoUncertainty_IO, rotationNotOrthonormal)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string in = dir.file("intrinsics.yml"), ex = dir.file("extrinsics.yml");
    writePaperRigPair(in, ex);
    // 1e-5 away from a rotation: outside the 1e-6 tolerance.
    writeYaml(ex, [&](FileStorage& fs) { fs << "R" << Mat(r.R * (1 + 1e-5)) << "T" << Mat(r.T); });
    EXPECT_TRUE(throwsWith([&] { readCalibration(in + "," + ex); }, Error::StsBadArg,
                           {ex + ": node 'R' must be a rotation matrix (R^T R = I to 1e-6"}));
}

TEST(StereoUncertainty_IO, rotationIsAReflection)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string in = dir.file("intrinsics.yml"), ex = dir.file("extrinsics.yml");
    writePaperRigPair(in, ex);
    writeYaml(ex, [&](FileStorage& fs) { fs << "R" << Mat(-r.R) << "T" << Mat(r.T); });
    EXPECT_TRUE(throwsWith([&] { readCalibration(in + "," + ex); }, Error::StsBadArg,
                           {ex + ": node 'R' must be a rotation matrix", "det R = -1"}));
}

TEST(StereoUncertainty_IO, nonPositiveFocalLength)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string in = dir.file("intrinsics.yml"), ex = dir.file("extrinsics.yml");
    Matx33d A = r.A;
    A(1, 1) = -A(1, 1);
    writeStereoCalibPair(in, ex, Mat(r.A), Mat(r.D), Mat(A), Mat(r.D), Mat(r.R), Mat(r.T), r.imageSize, rtOnly());
    EXPECT_TRUE(throwsWith([&] { readCalibration(in + "," + ex); }, Error::StsBadArg,
                           {in + ": node 'M2' must have positive focal lengths", "fy = -4166.67"}));
}

TEST(StereoUncertainty_IO, notACameraMatrix)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string file = dir.file("camera.yml");
    Matx33d A = r.A;
    A(2, 2) = 2;
    writeYaml(file, [&](FileStorage& fs) { fs << "camera_matrix" << Mat(A) << "distortion_coefficients" << Mat(r.D); });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsBadArg,
                           {file + ": node 'camera_matrix' must be a camera matrix [fx s cx; 0 fy cy; 0 0 1]"}));
}

TEST(StereoUncertainty_IO, nonFiniteEntry)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string file = dir.file("camera.yml");
    Matx<double, 1, 5> D = r.D;
    D(0, 1) = std::numeric_limits<double>::quiet_NaN();
    writeYaml(file, [&](FileStorage& fs) { fs << "camera_matrix" << Mat(r.A) << "distortion_coefficients" << Mat(D); });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsBadArg,
                           {file + ": node 'distortion_coefficients' must be finite, entry (0,1)"}));
}

TEST(StereoUncertainty_IO, imageWidthWithoutHeight)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string file = dir.file("camera.yml");
    writeYaml(file, [&](FileStorage& fs) {
        fs << "image_width" << 1600 << "camera_matrix" << Mat(r.A) << "distortion_coefficients" << Mat(r.D);
    });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": missing node 'image_height'"}));
}

TEST(StereoUncertainty_IO, imageWidthNotAPositiveInteger)
{
    TempDir dir;
    const RigArrays r = paperRigArrays();
    const std::string file = dir.file("camera.yml");
    writeYaml(file, [&](FileStorage& fs) {
        fs << "image_width" << 1600.5 << "image_height" << 1200 << "camera_matrix" << Mat(r.A)
           << "distortion_coefficients" << Mat(r.D);
    });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": node 'image_width' must be a positive integer, got the number 1600.5"}));
}

TEST(StereoUncertainty_IO, unknownModelValue)
{
    TempDir dir;
    const std::string file = dir.file("rig.yml");
    writeYaml(file, [](FileStorage& fs) { fs << "model" << "fisheye"; });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsBadArg,
                           {file + ": node 'model' must be one of \"pinhole_rig\"", "got \"fisheye\""}));
}

TEST(StereoUncertainty_IO, modelValueNotAString)
{
    TempDir dir;
    const std::string file = dir.file("rig.yml");
    writeYaml(file, [](FileStorage& fs) { fs << "model" << 3; });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": node 'model' must be a string", "got the integer 3"}));
}

TEST(StereoUncertainty_IO, modelReadErrorNamesTheFile)
{
    TempDir dir;
    const std::string file = dir.file("rig.yml");
    // A pinhole rig whose views are not a sequence of view maps: the model's read() fails.
    writeYaml(file, [](FileStorage& fs) { fs << "model" << "pinhole_rig" << "views" << "not views"; });
    try
    {
        readCalibration(file);
        ADD_FAILURE() << "nothing thrown";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.err.rfind(file + ": ", 0), 0u) << e.err;
        EXPECT_NE(e.err.find("views"), std::string::npos) << e.err;
    }
}

TEST(StereoUncertainty_IO, calibrationCovarianceNotSymmetric)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    Mat C = Mat::eye(32, 32, CV_64F);
    C.at<double>(0, 1) = 0.5;
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) { fs << "calibration_covariance" << C; });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsBadArg,
                           {file + ": node 'calibration_covariance' must be symmetric"}));
}

TEST(StereoUncertainty_IO, calibrationCovarianceNotPositiveSemiDefinite)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    Mat C = Mat::eye(32, 32, CV_64F);
    C.at<double>(3, 3) = -1;
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) { fs << "calibration_covariance" << C; });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsBadArg,
                           {file + ": node 'calibration_covariance' must be positive semi-definite"}));
}

TEST(StereoUncertainty_IO, calibrationCovarianceWrongSize)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) { fs << "calibration_covariance" << Mat::eye(30, 30, CV_64F); });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": node 'calibration_covariance' must be a 32x32 CV_64F matrix, got 30x30 CV_64F"}));
}

TEST(StereoUncertainty_IO, calibrationStdDeviationNegative)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    Mat sd = Mat::ones(32, 1, CV_64F);
    sd.at<double>(2) = -0.5;
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) { fs << "calibration_std_deviations" << sd; });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsBadArg,
                           {file + ": node 'calibration_std_deviations' entry 2 (view0.cx) must be a standard "
                                   "deviation >= 0, got -0.5"}));
}

TEST(StereoUncertainty_IO, calibrationStdDeviationsWrongLength)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig,
                    [&](FileStorage& fs) { fs << "calibration_std_deviations" << Mat::ones(18, 1, CV_64F); });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": node 'calibration_std_deviations' must be a 32x1 or 1x32", "got 18x1 CV_64F"}));
}

TEST(StereoUncertainty_IO, intrinsicsStdDeviationForMissingCoefficient)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    Mat intr = Mat::zeros(18, 1, CV_64F);
    intr.at<double>(9) = 1e-3;  // k4: the views have 5 coefficients
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) {
        fs << "intrinsics_std_deviations" << "[" << Mat::zeros(18, 1, CV_64F) << intr << "]";
    });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsBadArg,
                           {file + ": node 'intrinsics_std_deviations[1]' entry 9 (k4) must be 0: the model has no "
                                   "parameter 'view1.k4'"}));
}

TEST(StereoUncertainty_IO, intrinsicsStdDeviationsWrongNumberOfViews)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) {
        fs << "intrinsics_std_deviations" << "[" << Mat::zeros(18, 1, CV_64F) << "]";
    });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": node 'intrinsics_std_deviations' must be a sequence of 2 vectors",
                            "got a sequence of 1 element(s)"}));
}

TEST(StereoUncertainty_IO, extrinsicsStdDeviationsWrongLength)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) {
        fs << "extrinsics_std_deviations" << "[" << Mat::zeros(6, 1, CV_64F) << Mat::zeros(3, 1, CV_64F) << "]";
    });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": node 'extrinsics_std_deviations[1]' must be a 6x1 or 1x6", "got 3x1 CV_64F"}));
}

TEST(StereoUncertainty_IO, calibrationCovarianceNodesAreExclusive)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) {
        fs << "calibration_covariance" << Mat::eye(32, 32, CV_64F) << "calibration_std_deviations"
           << Mat::ones(32, 1, CV_64F);
    });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": nodes 'calibration_covariance', 'calibration_std_deviations'", "exclusive"}));
}

TEST(StereoUncertainty_IO, paramNamesMismatch)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    std::vector<String> names = rig->paramNames();
    std::swap(names[0], names[1]);
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) {
        fs << "param_names" << names << "calibration_std_deviations" << Mat::ones(32, 1, CV_64F);
    });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsBadArg,
                           {file + ": node 'param_names' entry 0 must be \"view0.fx\"",
                            "got the string \"view0.fy\""}));
}

TEST(StereoUncertainty_IO, imagePointSigmaNotPositive)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) { fs << "image_point_sigma" << 0.0; });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsBadArg,
                           {file + ": node 'image_point_sigma' must be a finite sigma > 0 (px), got 0"}));
}

TEST(StereoUncertainty_IO, imagePointSigmaNotANumber)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) { fs << "image_point_sigma" << "one"; });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": node 'image_point_sigma' must be a number (px), got the string \"one\""}));
}

TEST(StereoUncertainty_IO, imagePointCovarianceWrongSize)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) { fs << "image_point_covariance" << Mat::eye(2, 2, CV_64F); });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": node 'image_point_covariance' must be a 4x4 CV_64F matrix, got 2x2 CV_64F"}));
}

TEST(StereoUncertainty_IO, imagePointCovarianceSingular)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    Mat C = Mat::eye(4, 4, CV_64F);
    C.at<double>(3, 3) = 0;
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) { fs << "image_point_covariance" << C; });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsBadArg,
                           {file + ": node 'image_point_covariance' must be positive definite"}));
}

TEST(StereoUncertainty_IO, imagePointNodesAreExclusive)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) {
        fs << "image_point_sigma" << 1.0 << "image_point_covariance" << Mat::eye(4, 4, CV_64F);
    });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError,
                           {file + ": nodes 'image_point_sigma' and 'image_point_covariance' are mutually exclusive"}));
}

// Every output said "mm" although a calibration's lengths are in its target's unit (stereo_calib.cpp's are
// chessboard squares). The format carries an optional `unit` node: read from every kind of file, written
// back, "mm" for the built-ins, empty (the calibration's unit) when the file states none.
TEST(StereoUncertainty_IO, unitNode)
{
    TempDir dir;
    const Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    EXPECT_EQ("mm", readCalibration("paper-rig").unit);
    EXPECT_EQ("", readCalibration(su_test::dataPath("stereo_calib_intrinsics.yml") + "," +
                                  su_test::dataPath("stereo_calib_extrinsics.yml")).unit);
    const std::string file = dir.file("rig.yml");
    writeModuleYaml(file, rig, [&](FileStorage& fs) { fs << "unit" << "squares"; });
    const Calibration c = readCalibration(file);
    EXPECT_EQ("squares", c.unit);
    for (const char* ext : {".yml", ".json", ".xml"})
    {
        const std::string out = dir.file(std::string("out") + ext);
        writeCalibration(out, c);
        EXPECT_EQ("squares", readCalibration(out).unit) << ext;
    }
    writeModuleYaml(file, rig, [&](FileStorage& fs) { fs << "unit" << 3; });
    EXPECT_TRUE(throwsWith([&] { readCalibration(file); }, Error::StsParseError, {file + ": node 'unit'"}));
}

}  // namespace
}  // namespace opencv_test
