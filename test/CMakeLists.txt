# End-to-end tests: the tool and the samples run as a user would, on files. Each test/e2e_*.sh gets
# the tool's path, the repository root and a scratch directory of its own.
# They need the tool: with SU_BUILD_SAMPLES=OFF only the unit tests are built.
if(TARGET stereo_uncertainty_tool)
  file(GLOB _su_e2e CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e_*.sh)
  foreach(_script ${_su_e2e})
    get_filename_component(_name ${_script} NAME_WE)
    add_test(NAME ${_name}
      COMMAND bash ${_script} $<TARGET_FILE:stereo_uncertainty_tool> ${PROJECT_SOURCE_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/${_name}.work)
    set_tests_properties(${_name} PROPERTIES LABELS e2e TIMEOUT 600)
  endforeach()
  # The whole reproduction (Fig. 5-11, with the segments' calibration-error runs): 11 min on the shared 2-core
  # machine under load, a few minutes idle.
  set_tests_properties(e2e_reproduction PROPERTIES TIMEOUT 1800)
else()
  message(STATUS "stereo_uncertainty: end-to-end tests skipped (they need the tool: SU_BUILD_SAMPLES=OFF)")
endif()

# Heap allocations per point on the hot paths: a binary of its own, with a counting global operator new.
add_executable(test_hot_path_allocations allocations/test_hot_path_allocations.cpp)
target_link_libraries(test_hot_path_allocations PRIVATE opencv_stereo_uncertainty GTest::gtest_main)
target_compile_options(test_hot_path_allocations PRIVATE ${SU_WARNING_FLAGS})
gtest_discover_tests(test_hot_path_allocations DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
