// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "fuzz_targets.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "opencv2/stereo_uncertainty.hpp"
#include "errors_options.hpp"
#include "options.hpp"
#include "table_io.hpp"
#include "working_volume.hpp"

namespace su_fuzz {

using namespace cv::stereo_uncertainty;

namespace {

//! A scratch file of this process that holds `bytes`; removed when it goes out of scope.
class ScratchFile
{
public:
    ScratchFile(const std::string& ext, const std::string& bytes, int index = 0)
    {
        const char* dir = std::getenv("TMPDIR");
        path_ = std::string(dir && *dir ? dir : "/tmp") + "/su_fuzz_" + std::to_string(getpid()) + "_" +
                std::to_string(index) + ext;
        std::ofstream(path_, std::ios::binary).write(bytes.data(), (std::streamsize)bytes.size());
    }
    ~ScratchFile() { std::remove(path_.c_str()); }
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

const char* const kExtensions[4] = {".yml", ".xml", ".json", ".yaml"};

//! Uses a model once: a projection, a backprojection, its parameters and writing it back.
void exercise(const cv::Ptr<ImageFormationModel>& model)
{
    if (!model)
        return;
    for (int v = 0; v < model->numViews(); ++v)
    {
        cv::Vec2d p;
        model->projectPoint(v, cv::Vec3d(1, 2, 100), p);
        Ray r;
        model->backprojectPoint(v, cv::Vec2d(10, 20), r);
    }
    cv::Mat k;
    model->getParams(k);
    model->withParams(k);
    cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    model->write(fs);
    fs.releaseAndGetString();
}

}  // namespace

int calibration(const uint8_t* data, size_t size)
{
    if (size < 1)
        return 0;
    const std::string ext = kExtensions[data[0] & 3];
    const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    try
    {
        const size_t split = bytes.find('\xff');
        Calibration c;
        if (split != std::string::npos)
        {
            const ScratchFile a(ext, bytes.substr(0, split), 0), b(ext, bytes.substr(split + 1), 1);
            c = readCalibration(a.path() + "," + b.path());
        }
        else
        {
            const ScratchFile f(ext, bytes);
            c = readCalibration(f.path());
        }
        exercise(c.model);
    }
    catch (const cv::Exception&)
    {
    }
    return 0;
}

int covariance(const uint8_t* data, size_t size)
{
    static const cv::Ptr<ImageFormationModel> rig = builtinModel("paper-rig");
    if (size < 1)
        return 0;
    const ScratchFile f(kExtensions[data[0] & 3], std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
    try
    {
        readParamCovariance(f.path(), rig);
    }
    catch (const cv::Exception&)
    {
    }
    try
    {
        readImagePointCovariance(f.path(), 2);
    }
    catch (const cv::Exception&)
    {
    }
    return 0;
}

int csvTable(const uint8_t* data, size_t size)
{
    const ScratchFile f(".csv", std::string(reinterpret_cast<const char*>(data), size));
    for (const std::vector<std::string>& columns :
         {std::vector<std::string>{"x", "y", "z"}, std::vector<std::string>{"u1", "v1", "u2", "v2"}})
    {
        try
        {
            su_tool::readCsvTable(f.path(), columns);
        }
        catch (const su_tool::UsageError&)
        {
        }
    }
    return 0;
}

int options(const uint8_t* data, size_t size)
{
    std::vector<std::string> args = {"stereo_uncertainty", "fuzz"};
    std::string cur;
    for (size_t i = 0; i < size; ++i)
    {
        if (data[i] == 0)
        {
            args.push_back(cur);
            cur.clear();
        }
        else
            cur += (char)data[i];
    }
    args.push_back(cur);
    std::vector<char*> argv;
    for (std::string& a : args)
        argv.push_back(&a[0]);
    su_tool::Options opts("fuzz", "fuzz target",
                          {{"point", "X,Y,Z", "", false, "a point"},
                           {"z", "RANGE", "1000", false, "a range or list"},
                           {"sigma-p", "S", "1", false, "a number"},
                           {"samples", "N", "100", false, "an integer"},
                           {"method", "M", "linear", false, "a method list"},
                           {"calib-cov", "[FILE]", "", false, "an optional value"},
                           {"verbose", "", "", false, "a flag"}});
    try
    {
        // --help prints the help on stdout: keep the fuzzer's output readable.
        for (const std::string& a : args)
            if (a == "--help")
                return 0;
        if (!opts.parse((int)argv.size(), argv.data(), 2))
            return 0;
        if (opts.has("point"))
            su_tool::parsePoint(opts.str("point"), "--point");
        su_tool::parseRangeOrList(opts.str("z"), "--z");
        opts.number("sigma-p");
        opts.integer("samples");
        su_tool::methodList(opts, {"linear", "unscented", "montecarlo", "all"});
        opts.flag("verbose");
        opts.str("calib-cov");
    }
    catch (const su_tool::UsageError&)
    {
    }
    return 0;
}

}  // namespace su_fuzz
