// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// The tool's files: point tables in (CSV with a header) and out (CSV, or YAML/JSON/XML through
// cv::FileStorage), every output written through cv::stereo_uncertainty::AtomicFileWriter (a temporary file
// renamed at the end).
#ifndef STEREO_UNCERTAINTY_TOOL_TABLE_IO_HPP
#define STEREO_UNCERTAINTY_TOOL_TABLE_IO_HPP

#include <string>
#include <vector>

#include "opencv2/core.hpp"
#include "opencv2/stereo_uncertainty/utility.hpp"

namespace su_tool {

//! A numeric table read from a CSV file: the requested columns, in the requested order.
struct Table
{
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;
};

/** Reads a CSV file with a header line. Every requested column must be present, in any order; other columns
(an id, the status column that `project` writes) are ignored. Every requested cell must be a number. Blank
lines are skipped. Errors name the file, the line and the column. */
Table readCsvTable(const std::string& path, const std::vector<std::string>& columns);

/** Output format from the file name: "csv", "yml", "json" or "xml"; anything else is a UsageError. */
std::string outputFormat(const std::string& path, const std::string& command = std::string(),
                         bool structuredOnly = false);

/** Writes a table of numeric columns plus a final "status" text column. CSV: a header and one line per row
(numbers with 17 significant digits, "nan" for missing values). YAML/JSON/XML: a node `rootName` holding a
sequence of maps {column: value, ..., status: "..."}, without the missing (non-finite) values. */
void writeTable(const std::string& path, const std::string& rootName, const std::vector<std::string>& columns,
                const std::vector<std::vector<double>>& rows, const std::vector<std::string>& status);

//! cv::FileStorage flags for a format name ("yml", "json", "xml").
int fileStorageFlags(const std::string& format);

}  // namespace su_tool

#endif
