// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// Subcommand options of the stereo_uncertainty tool. cv::CommandLineParser accepts only --key=value; users
// also write --key value, and values may start with '-' (--points=-0.5,0,10). So each subcommand declares its
// options here and the parser accepts both forms, rejects unknown options and reports missing ones.
#ifndef STEREO_UNCERTAINTY_TOOL_OPTIONS_HPP
#define STEREO_UNCERTAINTY_TOOL_OPTIONS_HPP

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace su_tool {

//! A user error: the tool prints "stereo_uncertainty <cmd>: <message>" and exits with status 2.
struct UsageError : std::runtime_error
{
    explicit UsageError(const std::string& what) : std::runtime_error(what) {}
};

struct OptionSpec
{
    std::string key;       //!< without the leading "--"
    std::string value;     //!< value placeholder for the help ("FILE", "S"; "[FILE]" = optional); empty for a flag
    std::string defaultValue;  //!< used when absent; "" with required = false means "not given"
    bool required;
    std::string help;
};

class Options
{
public:
    Options(std::string command, std::string summary, std::vector<OptionSpec> specs);

    /** Parses argv[first..argc). Throws UsageError for an unknown option, a missing value or required option,
    or a stray positional argument. Returns false when --help was given (help already printed). */
    bool parse(int argc, char** argv, int first);

    bool has(const std::string& key) const;  //!< given on the command line (or has a default)
    std::string str(const std::string& key) const;
    double number(const std::string& key) const;          //!< throws UsageError naming the option if not a number
    long long integer(const std::string& key) const;      //!< throws UsageError if not an integer
    bool flag(const std::string& key) const;
    void printHelp() const;

private:
    const OptionSpec* find(const std::string& key) const;
    std::string command_, summary_;
    std::vector<OptionSpec> specs_;
    std::map<std::string, std::string> values_;
};

//! Parses a number with nothing after it; throws UsageError("<what>: '<text>' is not a number").
double parseNumber(const std::string& text, const std::string& what);
/** parseNumber() of a value that must be finite (an option's number, a point, a grid value): NaN and Inf
are refused, "WHAT: 'TEXT' is not a finite number". */
double parseFiniteNumber(const std::string& text, const std::string& what);

//! Splits on a separator, keeping empty fields.
std::vector<std::string> split(const std::string& s, char sep);

}  // namespace su_tool

#endif
