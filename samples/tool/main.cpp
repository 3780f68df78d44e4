// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// stereo_uncertainty: how wrong are the measurements of a stereoscopic system?
//   stereo_uncertainty <subcommand> [--key value | --key=value ...]
// Exit status: 0 when it ran (per-point failures are statuses in the output), 2 with a one-line message on
// stderr when it could not run.
#include <cstring>
#include <iostream>

#include "opencv2/core/utils/logger.hpp"

#include "commands.hpp"
#include "options.hpp"

namespace {

struct Subcommand
{
    const char* name;
    int (*run)(int, char**);
    const char* summary;
};

const Subcommand kSubcommands[] = {
    {"project", su_tool::cmdProject, "project world points (x,y,z) into every view"},
    {"triangulate", su_tool::cmdTriangulate, "triangulate image points (u1,v1,...,uN,vN) optimally"},
    {"point", su_tool::cmdPoint, "predict the bias and covariance of a triangulated point, by every method"},
    {"measure", su_tool::cmdMeasure, "predict the error and confidence interval of a length, area, distance or angle"},
    {"sweep", su_tool::cmdSweep, "evaluate the methods over a grid of the working volume (one row per cell)"},
    {"design", su_tool::cmdDesign, "choose a system's design parameters (rig, endoscope) from its predicted error"},
    {"corners", su_tool::cmdCorners, "find the chessboard corners of every stereo pair of an image list"},
    {"calibrate", su_tool::cmdCalibrate, "calibrate a rig from chessboard pairs, with its full calibration covariance"},
    {"demo", su_tool::cmdDemo, "the main job: project, add noise, triangulate on a built-in system, print errors"},
};

void usage(std::ostream& os)
{
    os << "usage: stereo_uncertainty <subcommand> [options]   (stereo_uncertainty <subcommand> --help)\n\n"
          "Error estimation for stereoscopic measuring systems (Gorevoy, Kolyuchkin, Machikhin 2018).\n\n"
          "subcommands:\n";
    for (const Subcommand& s : kSubcommands)
        os << "  " << s.name << std::string(14 - std::strlen(s.name), ' ') << s.summary << "\n";
}

}  // namespace

int main(int argc, char** argv)
{
    // OpenCV's own log lines (imread's and FileStorage's warnings on a missing file) would break the one-line
    // error contract: every failure is reported by the tool's own message.
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    if (argc < 2)
    {
        usage(std::cerr);
        return 2;
    }
    const std::string cmd = argv[1];
    if (cmd == "--help" || cmd == "-h" || cmd == "help")
    {
        usage(std::cout);
        return 0;
    }
    for (const Subcommand& s : kSubcommands)
        if (cmd == s.name)
        {
            try
            {
                return s.run(argc, argv);
            }
            catch (const su_tool::UsageError& e)
            {
                std::cerr << "stereo_uncertainty " << cmd << ": " << e.what() << std::endl;
            }
            catch (const cv::Exception& e)
            {
                std::string msg = e.err;
                for (char& ch : msg)
                    if (ch == '\n')
                        ch = ' ';
                std::cerr << "stereo_uncertainty " << cmd << ": " << msg << std::endl;
            }
            catch (const std::exception& e)
            {
                std::cerr << "stereo_uncertainty " << cmd << ": " << e.what() << std::endl;
            }
            return 2;
        }
    std::cerr << "stereo_uncertainty: unknown subcommand '" << cmd << "' (see stereo_uncertainty --help)" << std::endl;
    return 2;
}
