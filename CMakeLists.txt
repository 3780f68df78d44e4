# Standalone build of the stereo_uncertainty module against an installed OpenCV (Debian's 4.6),
# with its unit tests, benchmarks, the command-line tool and samples, and an installable CMake package.
# To build it inside OpenCV instead, pass -DOPENCV_EXTRA_MODULES_PATH=<this repo>/modules to OpenCV's cmake.
cmake_minimum_required(VERSION 3.16)
project(stereo_uncertainty VERSION 0.1.0 LANGUAGES CXX)

option(SU_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(SU_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SU_BUILD_SAMPLES "Build the command-line tool and the samples" ON)
option(SU_BUILD_FUZZERS "Build the libFuzzer targets fuzz/fuzz_* (clang; see test/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

# Warnings in our code are bugs: the set OpenCV's own build uses.
set(SU_WARNING_FLAGS -Wall -Wextra -Wshadow -Wmissing-declarations -Wsuggest-override -Wundef
    -Wno-deprecated-enum-enum-conversion -Wno-deprecated-anon-enum-enum-conversion)
if(SU_WERROR)
  list(APPEND SU_WARNING_FLAGS -Werror)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Boost.Math (header-only, Debian libboost-math-dev): chi-squared and normal distributions.
find_package(Boost 1.71 REQUIRED)
find_package(Threads REQUIRED)
# zlib (Debian zlib1g-dev, OpenCV's own dependency): the file readers inflate "*.gz" files as cv::FileStorage does.
find_package(ZLIB REQUIRED)
if(SU_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()
if(SU_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(modules/stereo_uncertainty)
if(SU_BUILD_SAMPLES)
  add_subdirectory(samples)
  add_subdirectory(fuzz)
endif()
if(SU_BUILD_TESTS)
  add_subdirectory(test)
endif()

# ---- CMake package: find_package(opencv_stereo_uncertainty) -----------------------------------------
include(CMakePackageConfigHelpers)
install(EXPORT opencv_stereo_uncertaintyTargets DESTINATION lib/cmake/opencv_stereo_uncertainty)
configure_package_config_file(cmake/opencv_stereo_uncertaintyConfig.cmake.in
  ${PROJECT_BINARY_DIR}/opencv_stereo_uncertaintyConfig.cmake
  INSTALL_DESTINATION lib/cmake/opencv_stereo_uncertainty)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/opencv_stereo_uncertaintyConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/opencv_stereo_uncertaintyConfig.cmake
  ${PROJECT_BINARY_DIR}/opencv_stereo_uncertaintyConfigVersion.cmake
  DESTINATION lib/cmake/opencv_stereo_uncertainty)
