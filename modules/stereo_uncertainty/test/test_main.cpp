// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "test_precomp.hpp"

#ifdef STEREO_UNCERTAINTY_STANDALONE
int main(int argc, char** argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
#else
CV_TEST_MAIN("")
#endif
