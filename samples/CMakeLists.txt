# The command-line tool and the samples (one small program per experiment of the paper).
file(GLOB _su_tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tool/*.cpp)
add_executable(stereo_uncertainty_tool ${_su_tool_sources})
set_target_properties(stereo_uncertainty_tool PROPERTIES OUTPUT_NAME stereo_uncertainty)
# The tool reads images (corners, calibrate): imgcodecs is the tool's dependency, not the module's.
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
target_link_libraries(stereo_uncertainty_tool PRIVATE opencv_stereo_uncertainty opencv_imgcodecs)
target_compile_options(stereo_uncertainty_tool PRIVATE ${SU_WARNING_FLAGS})
# The installed tool finds the installed library from its own location (bin/../lib), wherever the prefix is.
set_target_properties(stereo_uncertainty_tool PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
install(TARGETS stereo_uncertainty_tool RUNTIME DESTINATION bin)

file(GLOB _su_samples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src ${_su_samples})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE opencv_stereo_uncertainty)
  target_compile_options(${_name} PRIVATE ${SU_WARNING_FLAGS})
endforeach()

# The validation on real chessboard images (samples/validate_real_rig/README.md).
add_executable(validate_real_rig validate_real_rig/validate_real_rig.cpp)
target_link_libraries(validate_real_rig PRIVATE opencv_stereo_uncertainty)
target_compile_options(validate_real_rig PRIVATE ${SU_WARNING_FLAGS})
