// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Calibration files: the built-in models by name (builtin_models.cpp), the files of OpenCV's calibration
// samples (stereo_calib.cpp, calibration.cpp) and the module's own format, read and written through
// cv::FileStorage with the readers of persistence.hpp.
#include "precomp.hpp"
#include "array_utils.hpp"
#include "persistence.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <zlib.h>

namespace cv {
namespace stereo_uncertainty {

namespace {

// ---- registries ------------------------------------------------------------------------------------

template <class M> Ptr<ImageFormationModel> createEmpty() { return M::create(); }
template <class M> bool isInstance(const ImageFormationModel& m) { return dynamic_cast<const M*>(&m) != 0; }

struct ModelFormat
{
    const char* name;                                // value of the top-level node `model`
    Ptr<ImageFormationModel> (*create)();            // an empty model, filled by its read(fs.root())
    bool (*isInstance)(const ImageFormationModel&);  // whether writeCalibration() writes a model as this type
};

const ModelFormat kModelFormats[] = {
    {"pinhole_rig", &createEmpty<PinholeRigModel>, &isInstance<PinholeRigModel>},
    {"prism", &createEmpty<PrismModel>, &isInstance<PrismModel>},
    // Further model types are added here.
};

template <class T, size_t n>
String joinNames(const T (&table)[n], const char* quote)
{
    String s;
    for (size_t i = 0; i < n; ++i)
        s += (i ? ", " : "") + String(quote) + table[i].name + quote;
    return s;
}

String joinNames(const std::vector<String>& names)
{
    String s;
    for (size_t i = 0; i < names.size(); ++i)
        s += (i ? ", " : "") + names[i];
    return s;
}

// ---- reading nodes (persistence.hpp: one set of readers, one error style) --------------------------

using detail::describeMat;
using detail::describeNode;
using detail::fileError;
using detail::isNumber;
using detail::readFixedMatrix;
using detail::readMatrix;
using detail::readPositiveInt;
using detail::readVector;

// Rethrows a cv::Exception thrown by a callee with "<file>: " prefixed to its message.
CV_NORETURN void rethrowWithFile(const cv::Exception& e, const String& file)
{
    CV_Error(e.code, file + ": " + e.err);
}

Mat readVector3(const String& file, const FileNode& n, const String& name)
{
    return readVector(file, n, name, {3}, "a 3x1 or 1x3 CV_64F matrix");
}

const char* const kDistortionExpected =
    "a 1xN or Nx1 CV_64F matrix with N = 4, 5, 8, 12 or 14 distortion coefficients (or empty)";

Mat readDistortion(const String& file, const FileNode& n, const String& name)
{
    return readVector(file, n, name, {0, 4, 5, 8, 12, 14}, kDistortionExpected);
}

Mat readCameraMatrix(const String& file, const FileNode& n, const String& name)
{
    Mat A = readFixedMatrix(file, n, name, 3, 3);
    if (A.at<double>(1, 0) != 0 || A.at<double>(2, 0) != 0 || A.at<double>(2, 1) != 0 || A.at<double>(2, 2) != 1)
        fileError(Error::StsBadArg, file, format("node '%s' must be a camera matrix [fx s cx; 0 fy cy; 0 0 1], got last "
                                            "rows [%g %g %g; %g %g %g]", name.c_str(),
                                            A.at<double>(1, 0), A.at<double>(1, 1), A.at<double>(1, 2),
                                            A.at<double>(2, 0), A.at<double>(2, 1), A.at<double>(2, 2)));
    if (!(A.at<double>(0, 0) > 0) || !(A.at<double>(1, 1) > 0))
        fileError(Error::StsBadArg, file, format("node '%s' must have positive focal lengths, got fx = %g, fy = %g",
                                            name.c_str(), A.at<double>(0, 0), A.at<double>(1, 1)));
    return A;
}

// A 3x3 rotation matrix (checked) or a rotation vector (returned as 3x1), as PinholeRigModel::create() takes.
Mat readRotation(const String& file, const FileNode& n, const String& name)
{
    const String expected = "a 3x3 rotation matrix or a 3x1 or 1x3 rotation vector (CV_64F)";
    Mat m = readMatrix(file, n, name, expected);
    if (m.rows == 3 && m.cols == 3)
    {
        const double kRotationTol = 1e-6;  // the documented tolerance on R^T R = I
        const double orthoErr = norm(m.t() * m - Mat::eye(3, 3, CV_64F), NORM_INF);
        const double det = determinant(m);
        if (!(orthoErr <= kRotationTol) || !(det > 0))
            fileError(Error::StsBadArg, file,
                 format("node '%s' must be a rotation matrix (R^T R = I to 1e-6, det R > 0), got max |R^T R - I| = "
                        "%.3g and det R = %.9g", name.c_str(), orthoErr, det));
        return m;
    }
    if ((m.rows == 3 && m.cols == 1) || (m.rows == 1 && m.cols == 3))
    {
        return m.reshape(1, 3);
    }
    fileError(Error::StsParseError, file, "node '" + name + "' must be " + expected + ", got " + describeMat(m));
}

// ---- files -----------------------------------------------------------------------------------------

/** cv::FileStorage reads a file through zlib when its last extension is "gz" or "gz" and a digit (its
compression level), as in FileStorage::Impl::open. */
bool gzipName(const String& file)
{
    const size_t dot = file.rfind('.');
    if (dot == String::npos || file.compare(dot, 3, ".gz") != 0)
        return false;
    return file.size() == dot + 3 || (file.size() == dot + 4 && std::isdigit((unsigned char)file[dot + 3]));
}

/** The text cv::FileStorage will parse: the file's bytes, inflated as FileStorage inflates them for a gzip name,
so that the YAML structure check below sees what the parser would (the parser hangs on a compressed file too). */
String readText(const String& file)
{
    if (!gzipName(file))
    {
        std::ifstream in(file, std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }
    // A calibration or covariance file is kilobytes; a larger inflated text is not one (nor a zip bomb's).
    const size_t kMaxInflated = (size_t)256 << 20;
    gzFile gz = gzopen(file.c_str(), "rb");
    if (!gz)
        fileError(Error::StsObjectNotFound, file, "cannot open the file for reading");
    String text;
    std::vector<char> chunk(1 << 16);
    int n = 0;
    while ((n = gzread(gz, chunk.data(), (unsigned)chunk.size())) > 0 && text.size() <= kMaxInflated)
        text.append(chunk.data(), (size_t)n);
    // A truncated archive reads as far as it goes, with Z_BUF_ERROR left in gzerror (zlib's manual, gzread).
    int code = Z_OK;
    String zlibMessage = gzerror(gz, &code);
    gzclose(gz);
    if (zlibMessage.compare(0, file.size() + 2, file + ": ") == 0)  // zlib names the file as well
        zlibMessage.erase(0, file.size() + 2);
    if (n < 0 || (code != Z_OK && code != Z_STREAM_END))
        fileError(Error::StsParseError, file, "not a valid gzip file (zlib: " + zlibMessage + ")");
    if (text.size() > kMaxInflated)
        fileError(Error::StsParseError, file, "the compressed file inflates to more than 256 MiB");
    return text;
}

/** cv::FileStorage recognizes YAML by its first line "%YAML:1.0"; hand-written YAML often has none. Returns
the offset of the first significant character of `text` (after a UTF-8 byte order mark and white space) when
it starts with neither that directive nor what XML ('<'), JSON ('{') or gzip (0x1f) start with, so that it is
read as YAML; String::npos otherwise. */
size_t yamlWithoutDirective(const String& text)
{
    size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    while (i < text.size() && std::isspace((unsigned char)text[i]))
        ++i;
    if (i == text.size() || text.compare(i, 5, "%YAML") == 0 || text[i] == '<' || text[i] == '{' ||
        (unsigned char)text[i] == 0x1f)
        return String::npos;
    return i;
}

/** OpenCV 4.6's YAML parser (YAMLParser::parse) loops forever when a document ends before the end of the text
and what follows, three characters later, is a '-' that does not begin "---": after a "..." line, after a root
collection in flow style, or after an indented root (which ends at the first line indented less; "---" with content
on its own line indents the root too). A line break it does not see as one ('\r' alone, NUL) can hide such a root.
cv::FileStorage writes none of these, so a YAML text (what will be parsed, without its "%YAML" line's
replacement) that has one is refused before it reaches the parser: returns why, or an empty string. `firstLine` is
the number of the text's first line in the file. */
String yamlStructureProblem(const String& text, int firstLine)
{
    if (text.find('\0') != String::npos)
        return "the file contains a NUL byte";
    for (size_t i = text.find('\r'); i != String::npos; i = text.find('\r', i + 1))
        if (i + 1 == text.size() || text[i + 1] != '\n')
            return format("line %d has a carriage return that does not end the line",
                          firstLine + (int)std::count(text.begin(), text.begin() + (std::ptrdiff_t)i, '\n'));
    enum { kPreamble, kAfterStart, kRoot, kEnded } state = kPreamble;
    size_t begin = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    for (int line = firstLine; begin < text.size(); ++line)
    {
        size_t end = text.find('\n', begin);
        if (end == String::npos)
            end = text.size();
        const String l = text.substr(begin, end - begin);
        begin = end + 1;
        const size_t col = l.find_first_not_of(" \r");
        if (col == String::npos || l[col] == '#')
            continue;  // blank or a comment
        const String token = l.substr(col);
        const bool documentStart = token.compare(0, 3, "---") == 0, documentEnd = token.compare(0, 3, "...") == 0;
        if (state == kPreamble && token[0] == '%')
            continue;  // a directive
        if (state == kPreamble && documentStart)
        {
            const size_t rest = token.find_first_not_of(" \r", 3);
            if (rest != String::npos && token[rest] != '#')
                return format("line %d has content after '---' (put it on the next line)", line);
            state = kAfterStart;
            continue;
        }
        if (state == kPreamble || state == kAfterStart)
        {
            if (col != 0)
                return format("line %d: the top-level collection must start in the first column", line);
            if (token[0] == '{' || token[0] == '[')
                return format("line %d: a top-level collection in flow style ('%c') is not supported in YAML",
                              line, token[0]);
            state = documentEnd ? kEnded : kRoot;
            continue;
        }
        if (state == kEnded)
            return format("line %d: content after the end of the YAML document ('...'); one document per file", line);
        if (documentStart)
            return format("line %d: a second YAML document ('---'); one document per file", line);
        if (documentEnd)
            state = kEnded;
    }
    return String();
}

/** OpenCV 4.6's XML parser dereferences a null pointer (a crash, not an exception) when an attribute's '=' is
followed by nothing but white space up to the end of the text (`<?xml version=`, `<M1 type_id=`): the end of
the file as it reads it, which a NUL byte can bring forward (it reads line by line, a NUL ends a line's text).
cv::FileStorage writes neither, so an XML text with either is refused before it reaches the parser: returns why,
or an empty string. */
String xmlStructureProblem(const String& text)
{
    if (text.find('\0') != String::npos)
        return "the file contains a NUL byte";
    const size_t last = text.find_last_not_of(" \t\r\n\v\f");
    if (last != String::npos && text[last] == '=')
        return format("line %d: the file ends after an attribute's '=', inside a tag",
                      1 + (int)std::count(text.begin(), text.begin() + (std::ptrdiff_t)last, '\n'));
    return String();
}

/** One opened calibration file. Errors name the file as the user wrote it. */
class InputFile
{
public:
    explicit InputFile(const String& file) : file_(file)
    {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(std::filesystem::path(file), ec))
            fileError(Error::StsObjectNotFound, file, "cannot open the file: it does not exist or is not a regular file");
        try
        {
            const String text = readText(file);
            if (text.find_first_not_of(" \t\r\n") == String::npos)
                fileError(Error::StsParseError, file, "the file is empty");
            const size_t start = yamlWithoutDirective(text);
            const size_t first = text.find_first_not_of(" \t\r\n", text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0);
            const bool yaml = start != String::npos ||
                              (first != String::npos && text[first] != '<' && text[first] != '{' &&
                               (unsigned char)text[first] != 0x1f);
            if (yaml)
            {
                const size_t from = start != String::npos ? start : 0;
                const String problem = yamlStructureProblem(
                    text.substr(from), 1 + (int)std::count(text.begin(), text.begin() + (std::ptrdiff_t)from, '\n'));
                if (!problem.empty())
                    fileError(Error::StsParseError, file, "not a YAML file cv::FileStorage can read: " + problem);
            }
            else if (first != String::npos && text[first] == '<')
            {
                const String problem = xmlStructureProblem(text);
                if (!problem.empty())
                    fileError(Error::StsParseError, file, "not an XML file cv::FileStorage can read: " + problem);
            }
            const int memoryYaml = FileStorage::READ | FileStorage::MEMORY | FileStorage::FORMAT_YAML;
            const bool opened = start != String::npos ? fs_.open("%YAML:1.0\n" + text.substr(start), memoryYaml)
                                                      : fs_.open(file, FileStorage::READ);
            if (!opened)
                fileError(Error::StsObjectNotFound, file, "cannot open the file for reading");
        }
        catch (const cv::Exception& e)
        {
            if (e.err.compare(0, file.size() + 2, file + ": ") == 0)  // ours, already naming the file
                throw;
            fileError(Error::StsParseError, file, "not a valid XML, YAML or JSON file (" + e.func + ": " + e.err + ")");
        }
        catch (const std::exception& e)
        {
            // OpenCV's parsers let some std exceptions through (std::length_error from a string of a garbled
            // file: fuzz/regressions/covariance/filestorage_length_error): a parse error too, not a crash.
            fileError(Error::StsParseError, file, String("not a valid XML, YAML or JSON file (") + e.what() + ")");
        }
    }
    const String& name() const { return file_; }
    FileNode root() const { return fs_.root(); }
    FileNode operator[](const char* key) const { return fs_[key]; }
    bool has(const char* key) const { return !fs_[key].isNone(); }

private:
    String file_;
    FileStorage fs_;
};

/** A node looked for in a list of files: in `files[preferred]` first, then in the others. */
struct FoundNode
{
    String file;
    FileNode node;
};

FoundNode findNode(const std::vector<const InputFile*>& files, size_t preferred, const char* key,
                   const char* expected)
{
    if (files[preferred]->has(key))
        return FoundNode{files[preferred]->name(), (*files[preferred])[key]};
    for (size_t i = 0; i < files.size(); ++i)
        if (i != preferred && files[i]->has(key))
            return FoundNode{files[i]->name(), (*files[i])[key]};
    String hint;
    if (files.size() == 1 && (String(key) == "R" || String(key) == "T"))
        hint = "; a stereo_calib.cpp pair is read from \"intrinsics.yml,extrinsics.yml\"";
    fileError(Error::StsParseError, files[preferred]->name(),
         format("missing node '%s' (expected %s)", key, expected) + hint);
}

bool hasNode(const std::vector<const InputFile*>& files, const char* key)
{
    for (const InputFile* f : files)
        if (f->has(key))
            return true;
    return false;
}

/** image_width + image_height, or imageSize ([width, height]), from any of the files; Size() when absent. */
Size readOptionalImageSize(const std::vector<const InputFile*>& files)
{
    const bool hasW = hasNode(files, "image_width"), hasH = hasNode(files, "image_height");
    if (hasW || hasH)
    {
        const FoundNode w = findNode(files, 0, "image_width", "a positive integer, given with image_height");
        const FoundNode h = findNode(files, 0, "image_height", "a positive integer, given with image_width");
        return Size(readPositiveInt(w.file, w.node, "image_width"), readPositiveInt(h.file, h.node, "image_height"));
    }
    if (hasNode(files, "imageSize"))
    {
        const FoundNode s = findNode(files, 0, "imageSize", "");
        if (!s.node.isSeq() || s.node.size() != 2 || !s.node[0].isInt() || !s.node[1].isInt() ||
            (int)s.node[0] <= 0 || (int)s.node[1] <= 0)
            fileError(Error::StsParseError, s.file, "node 'imageSize' must be a sequence [width, height] of two positive "
                                               "integers, got " + describeNode(s.node));
        return Size((int)s.node[0], (int)s.node[1]);
    }
    return Size();
}

// Creates a model from already checked arrays; errors of the model are prefixed with the source name.
template <class F>
Ptr<ImageFormationModel> createModel(const String& source, F create)
{
    try
    {
        return create();
    }
    catch (const cv::Exception& e)
    {
        rethrowWithFile(e, source);
    }
}

// The pair of samples/cpp/stereo_calib.cpp (files[0] = intrinsics, files.back() = extrinsics), or one file.
//! The optional string node `unit` of any of the files (Calibration::unit), or empty.
String readOptionalUnit(const std::vector<const InputFile*>& files)
{
    for (const InputFile* f : files)
        if (f->has("unit"))
        {
            const FileNode n = (*f)["unit"];
            if (!n.isString() || ((String)n).empty())
                detail::wrongNode(f->name(), n, "unit", "a non-empty string naming the length unit (e.g. \"mm\")");
            return (String)n;
        }
    return String();
}

Calibration readStereoCalib(const std::vector<const InputFile*>& files)
{
    const size_t in = 0, ex = files.size() - 1;
    const char* kCam = "a 3x3 CV_64F camera matrix";
    const FoundNode m1 = findNode(files, in, "M1", kCam), d1 = findNode(files, in, "D1", kDistortionExpected);
    const FoundNode m2 = findNode(files, in, "M2", kCam), d2 = findNode(files, in, "D2", kDistortionExpected);
    const FoundNode r = findNode(files, ex, "R", "a 3x3 CV_64F rotation matrix");
    const FoundNode t = findNode(files, ex, "T", "a 3x1 CV_64F translation");
    const Mat M1 = readCameraMatrix(m1.file, m1.node, "M1"), D1 = readDistortion(d1.file, d1.node, "D1");
    const Mat M2 = readCameraMatrix(m2.file, m2.node, "M2"), D2 = readDistortion(d2.file, d2.node, "D2");
    const Mat R = readRotation(r.file, r.node, "R"), T = readVector3(t.file, t.node, "T");
    const Size imageSize = readOptionalImageSize(files);
    String source = files[0]->name();
    for (size_t i = 1; i < files.size(); ++i)
        source += "," + files[i]->name();
    Calibration c;
    c.model = createModel(source, [&] { return PinholeRigModel::create(M1, D1, M2, D2, imageSize, R, T); });
    c.unit = readOptionalUnit(files);
    return c;
}

// A single camera of samples/cpp/calibration.cpp, as a one-view rig.
Calibration readSingleCamera(const InputFile& f)
{
    const std::vector<const InputFile*> files{&f};
    const FoundNode m = findNode(files, 0, "camera_matrix", "a 3x3 CV_64F camera matrix");
    const FoundNode d = findNode(files, 0, "distortion_coefficients", kDistortionExpected);
    const Mat A = readCameraMatrix(f.name(), m.node, "camera_matrix");
    const Mat D = readDistortion(f.name(), d.node, "distortion_coefficients");
    const std::vector<Size> sizes{readOptionalImageSize(files)};
    Calibration c;
    c.model = createModel(f.name(), [&] {
        return PinholeRigModel::createMultiView(std::vector<Mat>{A}, std::vector<Mat>{D}, sizes,
                                                std::vector<Mat>{Mat::zeros(3, 1, CV_64F)},
                                                std::vector<Mat>{Mat::zeros(3, 1, CV_64F)});
    });
    c.unit = readOptionalUnit(files);
    return c;
}

// ---- the module's own format: optional error nodes ------------------------------------------------------

// calibrateCameraExtended's stdDeviationsIntrinsics order, and stdDeviationsExtrinsics' per view.
const char* const kIntrinsicsStdNames[18] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3",
                                             "k4", "k5", "k6", "s1", "s2", "s3", "s4", "taux", "tauy"};
const char* const kExtrinsicsStdNames[6] = {"rx", "ry", "rz", "tx", "ty", "tz"};

void checkParamNames(const String& file, const FileNode& n, const std::vector<String>& names)
{
    if (!n.isSeq() || n.size() != names.size())
        fileError(Error::StsParseError, file, format("node 'param_names' must be a sequence of the model's %d parameter "
                                                "names, got ", (int)names.size()) + describeNode(n));
    for (int i = 0; i < (int)names.size(); ++i)
        if (!n[i].isString() || (String)n[i] != names[i])
            fileError(Error::StsBadArg, file,
                 format("node 'param_names' entry %d must be \"%s\" (the model's parameter %d), got ", i,
                        names[i].c_str(), i) + describeNode(n[i]));
}

// Adds per-view standard deviations, mapped by name ("view<i>.<entry>"), to the diagonal variance vector.
void addViewStdDeviations(const String& file, const FileNode& n, const char* node, const char* const* entries,
                          int numEntries, const ImageFormationModel& model, const std::vector<String>& names,
                          std::vector<double>& variances)
{
    const int nv = model.numViews();
    if (!n.isSeq() || (int)n.size() != nv)
        fileError(Error::StsParseError, file, format("node '%s' must be a sequence of %d vectors (one per view) of %d "
                                                "standard deviations, got ", node, nv, numEntries) + describeNode(n));
    for (int v = 0; v < nv; ++v)
    {
        const String name = format("%s[%d]", node, v);
        const Mat sd = readVector(file, n[v], name, {numEntries}, format("a %dx1 or 1x%d CV_64F matrix", numEntries,
                                                                         numEntries));
        for (int j = 0; j < numEntries; ++j)
        {
            const double s = sd.at<double>(j);
            if (!(s >= 0))
                fileError(Error::StsBadArg, file, format("node '%s' entry %d (%s) must be a standard deviation >= 0, got %g",
                                                    name.c_str(), j, entries[j], s));
            const String param = format("view%d.%s", v, entries[j]);
            const auto it = std::find(names.begin(), names.end(), param);
            if (it == names.end())
            {
                if (s != 0)
                    fileError(Error::StsBadArg, file, format("node '%s' entry %d (%s) must be 0: the model has no parameter "
                                                        "'%s', got %g", name.c_str(), j, entries[j], param.c_str(), s));
                continue;
            }
            variances[it - names.begin()] = s * s;
        }
    }
}

Mat readParamCovariance(const String& file, const FileNode& root, const ImageFormationModel& model)
{
    const int np = model.numParams();
    const std::vector<String> names = model.paramNames();
    if (!root["param_names"].isNone())
        checkParamNames(file, root["param_names"], names);
    const bool hasCov = !root["calibration_covariance"].isNone();
    const bool hasStd = !root["calibration_std_deviations"].isNone();
    const bool hasViewStd = !root["intrinsics_std_deviations"].isNone() || !root["extrinsics_std_deviations"].isNone();
    if (hasCov + hasStd + hasViewStd > 1)
        fileError(Error::StsParseError, file, "nodes 'calibration_covariance', 'calibration_std_deviations' and "
                                         "'intrinsics_std_deviations'/'extrinsics_std_deviations' are mutually "
                                         "exclusive; give at most one of them");
    if (hasCov)
    {
        const Mat C = readFixedMatrix(file, root["calibration_covariance"], "calibration_covariance", np, np);
        try
        {
            return detail::checkCovariance(C, np, "node 'calibration_covariance'", false);
        }
        catch (const cv::Exception& e)
        {
            rethrowWithFile(e, file);
        }
    }
    std::vector<double> variances(np, 0.0);
    if (hasStd)
    {
        const Mat sd = readVector(file, root["calibration_std_deviations"], "calibration_std_deviations", {np},
                                  format("a %dx1 or 1x%d CV_64F matrix (one standard deviation per parameter, in "
                                         "param_names order)", np, np));
        for (int j = 0; j < np; ++j)
        {
            const double s = sd.at<double>(j);
            if (!(s >= 0))
                fileError(Error::StsBadArg, file,
                     format("node 'calibration_std_deviations' entry %d (%s) must be a standard deviation >= 0, "
                            "got %g", j, names[j].c_str(), s));
            variances[j] = s * s;
        }
    }
    else if (hasViewStd)
    {
        if (!root["intrinsics_std_deviations"].isNone())
            addViewStdDeviations(file, root["intrinsics_std_deviations"], "intrinsics_std_deviations",
                                 kIntrinsicsStdNames, 18, model, names, variances);
        if (!root["extrinsics_std_deviations"].isNone())
            addViewStdDeviations(file, root["extrinsics_std_deviations"], "extrinsics_std_deviations",
                                 kExtrinsicsStdNames, 6, model, names, variances);
    }
    else
        return Mat();
    return Mat::diag(Mat(variances, true));
}

Mat readImagePointCovariance(const String& file, const FileNode& root, int numViews)
{
    const int n = 2 * numViews;
    const FileNode sigma = root["image_point_sigma"], cov = root["image_point_covariance"];
    if (!sigma.isNone() && !cov.isNone())
        fileError(Error::StsParseError, file,
             "nodes 'image_point_sigma' and 'image_point_covariance' are mutually exclusive; give at most one of them");
    if (!sigma.isNone())
    {
        if (!isNumber(sigma))
            fileError(Error::StsParseError, file,
                 "node 'image_point_sigma' must be a number (px), got " + describeNode(sigma));
        const double s = (double)sigma;
        if (!(s > 0) || !std::isfinite(s))
            fileError(Error::StsBadArg, file, format("node 'image_point_sigma' must be a finite sigma > 0 (px), got %g", s));
        return Mat::eye(n, n, CV_64F) * (s * s);
    }
    if (!cov.isNone())
    {
        const Mat C = readFixedMatrix(file, cov, "image_point_covariance", n, n);
        try
        {
            return detail::checkCovariance(C, n, "node 'image_point_covariance'", true);
        }
        catch (const cv::Exception& e)
        {
            rethrowWithFile(e, file);
        }
    }
    return Mat();
}

Calibration readModuleFile(const InputFile& f)
{
    const FileNode typeNode = f["model"];
    const String accepted = joinNames(kModelFormats, "\"");
    if (!typeNode.isString())
        fileError(Error::StsParseError, f.name(), "node 'model' must be a string naming the model type (" + accepted +
                                             "), got " + describeNode(typeNode));
    const String type = (String)typeNode;
    const ModelFormat* modelFormat = 0;
    for (const ModelFormat& m : kModelFormats)
        if (type == m.name)
            modelFormat = &m;
    if (!modelFormat)
        fileError(Error::StsBadArg, f.name(), "node 'model' must be one of " + accepted + ", got \"" + type + "\"");
    Calibration c;
    try
    {
        c.model = modelFormat->create();
        c.model->read(f.root());
    }
    catch (const cv::Exception& e)
    {
        rethrowWithFile(e, f.name());
    }
    if (c.model->numViews() < 1)
        fileError(Error::StsParseError, f.name(), "the " + type + " model read from the file has no views");
    c.paramCovariance = readParamCovariance(f.name(), f.root(), *c.model);
    c.imagePointCovariance = readImagePointCovariance(f.name(), f.root(), c.model->numViews());
    c.unit = readOptionalUnit({&f});
    return c;
}

Calibration readSingleFile(const String& file)
{
    const InputFile f(file);
    if (f.has("model"))
        return readModuleFile(f);
    if (f.has("M1"))
        return readStereoCalib({&f});
    if (f.has("camera_matrix"))
        return readSingleCamera(f);
    const String hint = f.has("R") ? "; it holds 'R': a stereo_calib.cpp pair is read from "
                                     "\"intrinsics.yml,extrinsics.yml\"" : "";
    fileError(Error::StsParseError, file, "not a calibration file: expected a top-level node 'model' (the module's format), "
                                     "'M1' (with D1, M2, D2, R, T: stereo_calib.cpp) or 'camera_matrix' (with "
                                     "distortion_coefficients: calibration.cpp)" + hint);
}

String trim(const String& s)
{
    const size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    return b == String::npos ? String() : s.substr(b, e - b + 1);
}

// ---- writing ---------------------------------------------------------------------------------------

int formatFromExtension(const String& filename)
{
    String ext = std::filesystem::path(filename).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return (char)std::tolower(ch); });
    if (ext == ".yml" || ext == ".yaml")
        return FileStorage::FORMAT_YAML;
    if (ext == ".xml")
        return FileStorage::FORMAT_XML;
    if (ext == ".json")
        return FileStorage::FORMAT_JSON;
    CV_Error(Error::StsBadArg, "writeCalibration: filename must end in .yml, .yaml, .xml or .json, got '" +
                               filename + "'");
}

// True when sqrt(v)^2 == v in double precision for every v: a standard deviation written with 17 digits then
// squared on reading gives back v exactly.
bool squareRootsRoundTrip(const std::vector<double>& v)
{
    for (double x : v)
    {
        const double s = std::sqrt(x);
        if (!(s * s == x))
            return false;
    }
    return true;
}

// A model's write() writes its own type node `model`; a file whose `model` is not `type` could not be read
// back, so the model is written to memory first and checked, before any file is created.
void checkModelWritesType(const ImageFormationModel& model, const char* type)
{
    FileStorage mem(".yml", FileStorage::WRITE | FileStorage::MEMORY | FileStorage::FORMAT_YAML);
    model.write(mem);
    const FileStorage back(mem.releaseAndGetString(), FileStorage::READ | FileStorage::MEMORY);
    const FileNode m = back["model"];
    if (!m.isString() || (String)m != type)
        CV_Error(Error::StsError, format("writeCalibration: the %s model's write() must write the node model: \"%s\", "
                                         "got ", type, type) + describeNode(m));
}

void writeContents(FileStorage& fs, int format, const Calibration& c, const Mat& paramCov,
                   const Mat& imageCov)
{
    if (format != FileStorage::FORMAT_JSON)
    {
        fs.writeComment("Calibration of the stereo_uncertainty module (cv::stereo_uncertainty::readCalibration).");
        fs.writeComment("Format: see opencv2/stereo_uncertainty/io.hpp and samples/data/README.md.");
    }
    c.model->write(fs);  // its nodes, the type node `model` included (see checkModelWritesType)
    if (!c.unit.empty())
        fs << "unit" << c.unit;
    if (!paramCov.empty())
    {
        fs << "param_names" << c.model->paramNames();
        std::vector<double> variances;
        paramCov.diag().copyTo(variances);
        if (countNonZero(paramCov != Mat::diag(paramCov.diag())) == 0 && squareRootsRoundTrip(variances))
        {
            Mat sd;
            cv::sqrt(paramCov.diag(), sd);
            fs << "calibration_std_deviations" << sd;
        }
        else
            fs << "calibration_covariance" << paramCov;
    }
    if (!imageCov.empty())
    {
        const double v = imageCov.at<double>(0, 0);
        const Mat iso = Mat::eye(imageCov.size(), CV_64F) * v;
        if (countNonZero(imageCov != iso) == 0 && squareRootsRoundTrip({v}))
            fs << "image_point_sigma" << std::sqrt(v);
        else
            fs << "image_point_covariance" << imageCov;
    }
}

}  // namespace

// ---- public functions ------------------------------------------------------------------------------------

Calibration readCalibration(const String& source)
{
    const std::vector<String> builtins = builtinModelNames();
    if (std::find(builtins.begin(), builtins.end(), source) != builtins.end())
    {
        Calibration c;
        c.model = builtinModel(source);
        c.unit = "mm";
        return c;
    }
    std::error_code ec;
    const size_t comma = source.find(',');
    if (comma == String::npos || std::filesystem::exists(std::filesystem::path(source), ec))
    {
        if (comma == String::npos && !std::filesystem::exists(std::filesystem::path(source), ec))
            CV_Error(Error::StsObjectNotFound, source + ": no such file, and not a built-in model name (" +
                                               joinNames(builtins) + ")");
        return readSingleFile(source);
    }
    const String first = trim(source.substr(0, comma)), second = trim(source.substr(comma + 1));
    if (first.empty() || second.empty() || second.find(',') != String::npos)
        CV_Error(Error::StsBadArg, "readCalibration: source '" + source + "' must be a built-in name, a file, or two "
                                   "files separated by one comma (intrinsics.yml,extrinsics.yml)");
    const InputFile intrinsics(first), extrinsics(second);
    return readStereoCalib({&intrinsics, &extrinsics});
}

Ptr<ImageFormationModel> readModel(const String& source)
{
    return readCalibration(source).model;
}

void writeCalibration(const String& filename, const Calibration& calibration)
{
    const int format = formatFromExtension(filename);
    if (!calibration.model)
        CV_Error(Error::StsBadArg, "writeCalibration: calibration.model must not be empty");
    const char* type = 0;
    for (const ModelFormat& m : kModelFormats)
        if (m.isInstance(*calibration.model))
            type = m.name;
    if (!type)
        CV_Error(Error::StsBadArg, "writeCalibration: calibration.model must be of a type the module can write (" +
                                   joinNames(kModelFormats, "\"") + "), got a model of another type");
    checkModelWritesType(*calibration.model, type);
    const int np = calibration.model->numParams(), n2 = 2 * calibration.model->numViews();
    const Mat paramCov = calibration.paramCovariance.empty() ? Mat() :
        detail::checkCovariance(calibration.paramCovariance, np, "calibration.paramCovariance", false);
    const Mat imageCov = calibration.imagePointCovariance.empty() ? Mat() :
        detail::checkCovariance(calibration.imagePointCovariance, n2, "calibration.imagePointCovariance", true);

    AtomicFileWriter out(filename);  // the file appears only when complete (utility.hpp)
    const String& tmp = out.temporaryName();
    {
        FileStorage fs;
        bool opened = false;
        try
        {
            opened = fs.open(tmp, FileStorage::WRITE | format);
        }
        catch (const cv::Exception&)
        {
            opened = false;
        }
        if (!opened)
            CV_Error(Error::StsError, filename + ": cannot create the file (does its directory exist and is it "
                                      "writable?); the temporary file '" + tmp + "' could not be opened");
        try
        {
            writeContents(fs, format, calibration, paramCov, imageCov);
        }
        catch (const cv::Exception& e)
        {
            rethrowWithFile(e, filename);
        }
        fs.release();
    }
    out.commit();
}

Mat readParamCovariance(const String& filename, const Ptr<ImageFormationModel>& model)
{
    if (!model)
        CV_Error(Error::StsNullPtr, "model must not be null");
    const InputFile f(filename);
    const Mat C = readParamCovariance(f.name(), f.root(), *model);
    if (C.empty())
        fileError(Error::StsParseError, filename, "no calibration covariance: expected a node 'calibration_covariance', "
                                             "'calibration_std_deviations' or 'intrinsics_std_deviations'");
    return C;
}

Mat readImagePointCovariance(const String& filename, int numViews)
{
    if (numViews < 1)
        CV_Error(Error::StsOutOfRange, format("numViews must be >= 1, got %d", numViews));
    const InputFile f(filename);
    const Mat C = readImagePointCovariance(f.name(), f.root(), numViews);
    if (C.empty())
        fileError(Error::StsParseError, filename, "no image point error: expected a node 'image_point_sigma' or "
                                             "'image_point_covariance'");
    return C;
}

}  // namespace stereo_uncertainty
}  // namespace cv
