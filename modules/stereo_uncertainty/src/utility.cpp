// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The utilities of utility.hpp: the distribution quantiles (Boost.Math) and AtomicFileWriter (the
// interval arithmetic is in interval_arithmetic.cpp).
#include "precomp.hpp"

#include <cstdio>
#include <filesystem>
#include <random>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

namespace cv {
namespace stereo_uncertainty {

// ---- distribution quantiles -------------------------------------------------------------------------

double chiSquaredQuantile(double probability, int dof)
{
    if (!(probability > 0 && probability < 1))
        CV_Error(Error::StsOutOfRange, format("probability must be in (0, 1), got %g", probability));
    if (dof < 1)
        CV_Error(Error::StsOutOfRange, format("dof must be >= 1, got %d", dof));
    return boost::math::quantile(boost::math::chi_squared_distribution<double>((double)dof), probability);
}

double normalQuantile(double probability)
{
    if (!(probability > 0 && probability < 1))
        CV_Error(Error::StsOutOfRange, format("probability must be in (0, 1), got %g", probability));
    return boost::math::quantile(boost::math::normal_distribution<double>(), probability);
}

// ---- AtomicFileWriter ---------------------------------------------------------------------------------

AtomicFileWriter::AtomicFileWriter(const String& filename) : filename_(filename), committed_(false)
{
    std::error_code ec;
    const std::filesystem::path path(filename);
    const std::filesystem::path parent = path.parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
        CV_Error(Error::StsError, filename + ": cannot create the file: the directory '" + parent.string() +
                                  "' does not exist");
    std::random_device rd;
    const String tmp = "." + path.filename().string() + format(".tmp%08x%08x", (unsigned)rd(), (unsigned)rd());
    tmp_ = (parent / tmp).string();
}

AtomicFileWriter::~AtomicFileWriter()
{
    if (!committed_)
        std::remove(tmp_.c_str());
}

void AtomicFileWriter::commit()
{
    std::error_code ec;
    std::filesystem::rename(std::filesystem::path(tmp_), std::filesystem::path(filename_), ec);
    if (ec)
    {
        std::remove(tmp_.c_str());
        CV_Error(Error::StsError, filename_ + ": cannot replace the file with the temporary file written next to it (" +
                                  ec.message() + ")");
    }
    committed_ = true;
}

}  // namespace stereo_uncertainty
}  // namespace cv
