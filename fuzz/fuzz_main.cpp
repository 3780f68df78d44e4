// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
//
// One fuzz target, chosen at compile time (SU_FUZZ_TARGET), as libFuzzer's entry point or, with
// SU_FUZZ_REPLAY, as a program that runs every file given on the command line (or in a directory given) once:
// the regression tests of the inputs the fuzzers found.
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    return su_fuzz::SU_FUZZ_TARGET(data, size);
}

#ifdef SU_FUZZ_REPLAY
static int replayFile(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
    {
        std::cerr << path << ": cannot read" << std::endl;
        return 1;
    }
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    std::cout << "ok: " << path << std::endl;
    return 0;
}

int main(int argc, char** argv)
{
    int failures = 0, n = 0;
    for (int i = 1; i < argc; ++i)
    {
        struct stat st;
        if (stat(argv[i], &st) == 0 && S_ISDIR(st.st_mode))
        {
            DIR* d = opendir(argv[i]);
            while (const dirent* e = d ? readdir(d) : 0)
                if (e->d_name[0] != '.')
                {
                    failures += replayFile(std::string(argv[i]) + "/" + e->d_name);
                    ++n;
                }
            if (d)
                closedir(d);
        }
        else
        {
            failures += replayFile(argv[i]);
            ++n;
        }
    }
    std::cout << n << " inputs replayed" << std::endl;
    return failures ? 1 : 0;
}
#endif
