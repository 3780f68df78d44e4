// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace su_tool {

Options::Options(std::string command, std::string summary, std::vector<OptionSpec> specs)
    : command_(std::move(command)), summary_(std::move(summary)), specs_(std::move(specs))
{
    specs_.push_back({"help", "", "", false, "print this help and exit"});
    for (const OptionSpec& s : specs_)
        if (!s.defaultValue.empty())
            values_[s.key] = s.defaultValue;
}

const OptionSpec* Options::find(const std::string& key) const
{
    for (const OptionSpec& s : specs_)
        if (s.key == key)
            return &s;
    return nullptr;
}

bool Options::parse(int argc, char** argv, int first)
{
    std::map<std::string, bool> given;
    for (int i = first; i < argc; ++i)
    {
        const std::string arg = argv[i];
        if (arg == "-h")
        {
            printHelp();
            return false;
        }
        if (arg.size() < 3 || arg.compare(0, 2, "--") != 0)
            throw UsageError("unexpected argument '" + arg + "' (options are --key value or --key=value)");
        const size_t eq = arg.find('=');
        const std::string key = arg.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
        const OptionSpec* spec = find(key);
        if (!spec)
            throw UsageError("unknown option '--" + key + "' (see --help)");
        if (given.count(key))
            throw UsageError("option '--" + key + "' given twice");
        given[key] = true;
        if (spec->value.empty())
        {
            if (eq != std::string::npos)
                throw UsageError("option '--" + key + "' takes no value");
            values_[key] = "1";
            continue;
        }
        if (eq != std::string::npos)
            values_[key] = arg.substr(eq + 1);
        else
        {
            // "--key value": the value is the next argument unless that is another option ("--...").
            // An optional value ("[FILE]") may be absent: the option is then given with an empty value.
            const bool next = i + 1 < argc && std::string(argv[i + 1]).compare(0, 2, "--") != 0;
            if (next)
                values_[key] = argv[++i];
            else if (spec->value[0] == '[')
                values_[key] = "";
            else
                throw UsageError("option '--" + key + "' needs a value (" + spec->value + ")");
        }
    }
    if (values_.count("help"))
    {
        printHelp();
        return false;
    }
    for (const OptionSpec& s : specs_)
        if (s.required && !values_.count(s.key))
            throw UsageError("missing required option '--" + s.key + " " + s.value + "'");
    return true;
}

bool Options::has(const std::string& key) const { return values_.count(key) > 0; }

std::string Options::str(const std::string& key) const
{
    auto it = values_.find(key);
    return it == values_.end() ? std::string() : it->second;
}

bool Options::flag(const std::string& key) const { return values_.count(key) > 0; }

double parseNumber(const std::string& text, const std::string& what)
{
    const char* s = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    while (end && (*end == ' ' || *end == '\t' || *end == '\r'))
        ++end;
    if (text.empty() || end == s || *end != '\0' || errno == ERANGE)
        throw UsageError(what + ": '" + text + "' is not a number");
    return v;
}

double parseFiniteNumber(const std::string& text, const std::string& what)
{
    const double v = parseNumber(text, what);
    if (!std::isfinite(v))
        throw UsageError(what + ": '" + text + "' is not a finite number");
    return v;
}

double Options::number(const std::string& key) const { return parseFiniteNumber(str(key), "--" + key); }

long long Options::integer(const std::string& key) const
{
    const std::string t = str(key);
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (t.empty() || *end != '\0' || errno == ERANGE)
        throw UsageError("--" + key + ": '" + t + "' is not an integer");
    return v;
}

void Options::printHelp() const
{
    std::cout << "usage: stereo_uncertainty " << command_;
    for (const OptionSpec& s : specs_)
        if (s.required)
            std::cout << " --" << s.key << " " << s.value;
    std::cout << " [options]\n\n" << summary_ << "\n\noptions (--key value or --key=value):\n";
    for (const OptionSpec& s : specs_)
    {
        std::string left = "  --" + s.key + (s.value.empty() ? "" : " " + s.value);
        if (left.size() < 26)
            left.resize(26, ' ');
        else
            left += "\n" + std::string(26, ' ');
        std::cout << left << s.help;
        if (!s.defaultValue.empty())
            std::cout << " (default " << s.defaultValue << ")";
        if (s.required)
            std::cout << " (required)";
        std::cout << "\n";
    }
}

std::vector<std::string> split(const std::string& s, char sep)
{
    std::vector<std::string> out;
    size_t start = 0;
    for (;;)
    {
        const size_t pos = s.find(sep, start);
        out.push_back(s.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
        if (pos == std::string::npos)
            break;
        start = pos + 1;
    }
    return out;
}

}  // namespace su_tool
