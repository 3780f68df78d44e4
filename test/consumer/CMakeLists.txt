# A user's own project using the installed module (the README's example of find_package).
cmake_minimum_required(VERSION 3.16)
project(consumer CXX)
find_package(opencv_stereo_uncertainty REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE opencv_stereo_uncertainty)
