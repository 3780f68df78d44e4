// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "persistence.hpp"

namespace cv {
namespace stereo_uncertainty {
namespace detail {

String nodeName(const String& name) { return "node '" + name + "'"; }

String describeNode(const FileNode& n)
{
    if (n.isNone())
        return "an empty node";
    if (n.isInt())
        return format("the integer %d", (int)n);
    if (n.isReal())
        return format("the number %g", (double)n);
    if (n.isString())
        return "the string \"" + (String)n + "\"";
    if (n.isSeq())
        return format("a sequence of %d element(s)", (int)n.size());
    if (n.isMap())
        return "a map that is not a matrix";
    return "a node of an unknown kind";
}

bool isNumber(const FileNode& n) { return n.isInt() || n.isReal(); }

bool isMissing(const FileNode& n) { return n.empty() || n.isNone(); }

void fileError(int code, const String& file, const String& message)
{
    CV_Error(code, file.empty() ? message : file + ": " + message);
}

void wrongNode(const String& file, const FileNode& n, const String& name, const String& expected)
{
    fileError(Error::StsParseError, file, nodeName(name) + " must be " + expected + ", got " + describeNode(n));
}

void missingNode(const String& file, const String& name, const String& expected)
{
    fileError(Error::StsParseError, file, "missing " + nodeName(name) + " (expected " + expected + ")");
}

FileNode requireNode(const String& file, const FileNode& parent, const char* key, const String& name,
                     const String& expected)
{
    const FileNode n = parent[key];
    if (isMissing(n))
        missingNode(file, name, expected);
    return n;
}

Mat readMatrix(const String& file, const FileNode& n, const String& name, const String& expected)
{
    const String prefix = nodeName(name) + " must be " + expected + ", got ";
    Mat m;
    if (n.isMap() && !n["dt"].isNone() && !n["data"].isNone())
    {
        // rows x cols must be integers that the data can fill: OpenCV allocates rows x cols before it reads the
        // data, so a huge size with little data would allocate gigabytes (fuzz/regressions/calibration/
        // matrix_size_beyond_its_data).
        const FileNode rows = n["rows"], cols = n["cols"], data = n["data"];
        if (!rows.isInt() || !cols.isInt() || (int)rows < 0 || (int)cols < 0 ||
            (data.isSeq() && (double)(int)rows * (int)cols > (double)data.size()))
            fileError(Error::StsParseError, file, prefix + "a malformed matrix (its rows x cols do not match its data)");
        try
        {
            n >> m;
        }
        catch (const std::exception&)  // cv::Exception, or a std exception OpenCV's reader lets through
        {
            fileError(Error::StsParseError, file, prefix + "a malformed matrix");
        }
    }
    else if (n.isSeq())
    {
        m.create((int)n.size(), 1, CV_64F);
        int i = 0;
        for (FileNodeIterator it = n.begin(); it != n.end(); ++it, ++i)
        {
            if (!isNumber(*it))
                fileError(Error::StsParseError, file,
                          prefix + format("a sequence whose element %d is ", i) + describeNode(*it));
            m.at<double>(i) = (double)*it;
        }
    }
    else
        wrongNode(file, n, name, expected);
    if (m.empty())
        return Mat(0, 0, CV_64F);
    if (m.channels() != 1 || (m.depth() != CV_64F && m.depth() != CV_32F))
        fileError(Error::StsParseError, file, prefix + describeMat(m));
    Mat d;
    m.convertTo(d, CV_64F);
    for (int r = 0; r < d.rows; ++r)
        for (int c = 0; c < d.cols; ++c)
            if (!std::isfinite(d.at<double>(r, c)))
                fileError(Error::StsBadArg, file, format("%s must be finite, entry (%d,%d) is %g",
                                                         nodeName(name).c_str(), r, c, d.at<double>(r, c)));
    return d;
}

Mat readFixedMatrix(const String& file, const FileNode& n, const String& name, int rows, int cols)
{
    const String expected = format("a %dx%d CV_64F matrix", rows, cols);
    Mat m = readMatrix(file, n, name, expected);
    if (m.rows != rows || m.cols != cols)
        fileError(Error::StsParseError, file, nodeName(name) + " must be " + expected + ", got " + describeMat(m));
    return m;
}

Mat readVector(const String& file, const FileNode& n, const String& name, const std::vector<int>& lengths,
               const String& expected)
{
    Mat m = readMatrix(file, n, name, expected);
    const bool isVector = m.empty() || m.rows == 1 || m.cols == 1;
    const int len = (int)m.total();
    if (!isVector || std::find(lengths.begin(), lengths.end(), len) == lengths.end())
        fileError(Error::StsParseError, file, nodeName(name) + " must be " + expected + ", got " + describeMat(m));
    return m.empty() ? Mat(0, 1, CV_64F) : m.reshape(1, len);
}

double readNumber(const String& file, const FileNode& n, const String& name, const String& expected)
{
    if (!isNumber(n))
        wrongNode(file, n, name, expected);
    return (double)n;
}

int readInt(const String& file, const FileNode& n, const String& name, const String& expected)
{
    if (!n.isInt())
        wrongNode(file, n, name, expected);
    return (int)n;
}

int readPositiveInt(const String& file, const FileNode& n, const String& name)
{
    if (!n.isInt() || (int)n <= 0)
        wrongNode(file, n, name, "a positive integer");
    return (int)n;
}

void checkMap(const String& file, const FileNode& n, const String& name, const String& expected)
{
    if (!n.isMap())
        wrongNode(file, n, name, expected);
}

void saveAtRoot(const Algorithm& a, const String& filename)
{
    FileStorage fs(filename, FileStorage::WRITE);
    if (!fs.isOpened())
        CV_Error(Error::StsError, format("%s: cannot open the file for writing", filename.c_str()));
    a.write(fs);
}

}  // namespace detail
}  // namespace stereo_uncertainty
}  // namespace cv
