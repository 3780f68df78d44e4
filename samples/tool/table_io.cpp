// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "table_io.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "options.hpp"

namespace su_tool {

static std::string trim(const std::string& s)
{
    const size_t a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos)
        return std::string();
    const size_t b = s.find_last_not_of(" \t\r");
    return s.substr(a, b - a + 1);
}

Table readCsvTable(const std::string& path, const std::vector<std::string>& columns)
{
    std::ifstream in(path);
    if (!in)
        throw UsageError(path + ": cannot open the file for reading");
    std::string line;
    int lineNo = 0;
    std::vector<std::string> header;
    while (std::getline(in, line))
    {
        ++lineNo;
        if (trim(line).empty())
            continue;
        for (const std::string& h : split(line, ','))
            header.push_back(trim(h));
        break;
    }
    if (header.empty())
        throw UsageError(path + ": empty file, expected a header line with columns " + cv::format("%zu", columns.size()));
    std::string expected;
    for (const std::string& c : columns)
        expected += (expected.empty() ? "" : ",") + c;
    std::vector<int> index(columns.size(), -1);
    for (size_t j = 0; j < header.size(); ++j)
    {
        for (size_t c = 0; c < columns.size(); ++c)
            if (header[j] == columns[c])
            {
                if (index[c] >= 0)
                    throw UsageError(path + ":" + std::to_string(lineNo) + ": column '" + header[j] + "' appears twice");
                index[c] = (int)j;
            }
        // Other columns (an id, the status written by `project`) are the user's: not read.
    }
    for (size_t c = 0; c < columns.size(); ++c)
        if (index[c] < 0)
            throw UsageError(path + ":" + std::to_string(lineNo) + ": missing column '" + columns[c] +
                             "', expected the columns " + expected);
    Table t;
    t.columns = columns;
    while (std::getline(in, line))
    {
        ++lineNo;
        if (trim(line).empty())
            continue;
        const std::vector<std::string> cells = split(line, ',');
        if (cells.size() != header.size())
            throw UsageError(path + ":" + std::to_string(lineNo) + ": " + std::to_string(cells.size()) +
                             " columns, expected " + std::to_string(header.size()));
        std::vector<double> row(columns.size());
        for (size_t c = 0; c < columns.size(); ++c)
            row[c] = parseNumber(trim(cells[index[c]]), path + ":" + std::to_string(lineNo) + ": column '" + columns[c] + "'");
        t.rows.push_back(row);
    }
    return t;
}

std::string outputFormat(const std::string& path, const std::string& command, bool structuredOnly)
{
    const std::string writes = structuredOnly ? ".json, .yml (.yaml) or .xml" : ".csv, .yml (.yaml), .json or .xml";
    const size_t dot = path.find_last_of('.');
    std::string ext = dot == std::string::npos ? std::string() : path.substr(dot + 1);
    for (char& ch : ext)
        ch = (char)std::tolower((unsigned char)ch);
    std::string fmt;
    if (ext == "csv" && !structuredOnly) fmt = "csv";
    else if (ext == "yml" || ext == "yaml") fmt = "yml";
    else if (ext == "json") fmt = "json";
    else if (ext == "xml") fmt = "xml";
    else
        throw UsageError(path + ": " + (ext == "csv" ? "" : "unknown output format '." + ext + "': ") +
                         (command.empty() ? "the output" : command) + " writes " + writes +
                         (ext == "csv" ? ", not .csv" : ""));
    return fmt;
}

int fileStorageFlags(const std::string& format)
{
    if (format == "json") return cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON;
    if (format == "xml") return cv::FileStorage::WRITE | cv::FileStorage::FORMAT_XML;
    return cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML;
}

static std::string formatNumber(double v)
{
    if (std::isnan(v))
        return "nan";
    return cv::format("%.17g", v);
}

void writeTable(const std::string& path, const std::string& rootName, const std::vector<std::string>& columns,
                const std::vector<std::vector<double>>& rows, const std::vector<std::string>& status)
{
    const std::string fmt = outputFormat(path);
    cv::stereo_uncertainty::AtomicFileWriter out(path);
    if (fmt == "csv")
    {
        std::ofstream f(out.temporaryName());
        if (!f)
            throw UsageError(path + ": cannot open the file for writing");
        for (const std::string& c : columns)
            f << c << ",";
        f << "status\n";
        for (size_t i = 0; i < rows.size(); ++i)
        {
            for (double v : rows[i])
                f << formatNumber(v) << ",";
            f << status[i] << "\n";
        }
        f.close();
        if (!f)
            throw UsageError(path + ": error while writing the file");
    }
    else
    {
        cv::FileStorage fs(out.temporaryName(), fileStorageFlags(fmt));
        if (!fs.isOpened())
            throw UsageError(path + ": cannot open the file for writing");
        fs << rootName << "[";
        for (size_t i = 0; i < rows.size(); ++i)
        {
            fs << "{";
            // A failed row's missing values are left out: YAML/XML/JSON have no portable NaN (FileStorage
            // would write ".Nan", which JSON readers reject), and the status says why they are missing.
            for (size_t c = 0; c < columns.size(); ++c)
                if (std::isfinite(rows[i][c]))
                    fs << columns[c] << rows[i][c];
            fs << "status" << status[i] << "}";
        }
        fs << "]";
        fs.release();
    }
    out.commit();
}

}  // namespace su_tool
