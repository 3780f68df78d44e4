# The stereo_uncertainty module. Two ways in:
#  - inside an OpenCV source build (-DOPENCV_EXTRA_MODULES_PATH=<repo>/modules): ocv_define_module does
#    everything (sources, headers, tests against opencv_ts, perf, the Python bindings);
#  - standalone, from the repository's top-level CMakeLists.txt, against an installed OpenCV.
set(the_description "Error estimation of stereoscopic measuring systems (Gorevoy et al. 2018)")

if(COMMAND ocv_define_module)
  # perf/ holds Google Benchmark programs (one BENCHMARK_MAIN each) for the standalone build, not opencv_ts
  # perf tests: OpenCV would link them all into one opencv_perf_stereo_uncertainty and fail. So this module
  # has no OpenCV perf target, whatever BUILD_PERF_TESTS says (the variable is shadowed in this directory
  # only; the other modules keep their perf tests).
  if(NOT OPENCV_INITIAL_PASS AND BUILD_PERF_TESTS)
    message(STATUS "stereo_uncertainty: no opencv_perf_stereo_uncertainty; its benchmarks (perf/, Google "
                   "Benchmark) are built by the module's standalone build (SU_BUILD_BENCHMARKS)")
    set(BUILD_PERF_TESTS OFF)
  endif()
  # In OpenCV's initial pass ocv_define_module only registers the module and returns from this file.
  ocv_define_module(stereo_uncertainty opencv_core opencv_imgproc opencv_calib3d WRAP python)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  get_target_property(_su_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  find_package(Boost 1.71 REQUIRED)  # Boost.Math, header-only
  list(APPEND _su_eigen_inc ${Boost_INCLUDE_DIRS})
  # zlib: the file readers inflate "*.gz" files as cv::FileStorage does, to check them before its parser.
  find_package(ZLIB REQUIRED)
  if(TARGET ${the_module})
    ocv_target_link_libraries(${the_module} PRIVATE ZLIB::ZLIB)
  endif()
  foreach(_t ${the_module} opencv_test_stereo_uncertainty opencv_perf_stereo_uncertainty)
    if(TARGET ${_t})
      target_include_directories(${_t} SYSTEM PRIVATE ${_su_eigen_inc})
      set_target_properties(${_t} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
    endif()
  endforeach()
  if(TARGET opencv_test_stereo_uncertainty)
    # White-box tests (test_triangulation_solver.cpp: the inline 3x3 solver) include src/ headers, as in the
    # standalone build below; ocv_define_module gives the test target only include/ and test/.
    target_include_directories(opencv_test_stereo_uncertainty PRIVATE ${CMAKE_CURRENT_LIST_DIR}/src)
    ocv_target_link_libraries(opencv_test_stereo_uncertainty PRIVATE ZLIB::ZLIB)  # test_io.cpp writes .gz files
  endif()
  return()
endif()

# ---- standalone build -------------------------------------------------------------------------------
file(GLOB _su_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE _su_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp)
add_library(opencv_stereo_uncertainty SHARED ${_su_sources} ${_su_headers})
target_include_directories(opencv_stereo_uncertainty
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(opencv_stereo_uncertainty PUBLIC ${OpenCV_LIBS} PRIVATE Eigen3::Eigen Boost::headers ZLIB::ZLIB)
target_include_directories(opencv_stereo_uncertainty SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# Hidden visibility as in OpenCV's own build: only CV_EXPORTS symbols are exported.
target_compile_definitions(opencv_stereo_uncertainty PRIVATE CVAPI_EXPORTS)
set_target_properties(opencv_stereo_uncertainty PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME opencv_stereo_uncertainty)
target_compile_options(opencv_stereo_uncertainty PRIVATE ${SU_WARNING_FLAGS})

if(SU_BUILD_TESTS)
  file(GLOB _su_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*.cpp)
  add_executable(opencv_test_stereo_uncertainty ${_su_tests})
  target_link_libraries(opencv_test_stereo_uncertainty PRIVATE opencv_stereo_uncertainty GTest::gtest Eigen3::Eigen
                                                              ZLIB::ZLIB)
  target_include_directories(opencv_test_stereo_uncertainty PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_compile_definitions(opencv_test_stereo_uncertainty PRIVATE STEREO_UNCERTAINTY_STANDALONE)
  target_compile_options(opencv_test_stereo_uncertainty PRIVATE ${SU_WARNING_FLAGS})
  gtest_discover_tests(opencv_test_stereo_uncertainty
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS unit ENVIRONMENT "SU_DATA_DIR=${PROJECT_SOURCE_DIR}/samples/data")
endif()

if(SU_BUILD_BENCHMARKS)
  file(GLOB _su_perf CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/perf/perf_*.cpp)
  foreach(_src ${_su_perf})
    get_filename_component(_name ${_src} NAME_WE)
    add_executable(${_name} ${_src})
    target_link_libraries(${_name} PRIVATE opencv_stereo_uncertainty benchmark::benchmark Eigen3::Eigen)
    target_include_directories(${_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_compile_options(${_name} PRIVATE ${SU_WARNING_FLAGS})
  endforeach()
endif()

install(TARGETS opencv_stereo_uncertainty EXPORT opencv_stereo_uncertaintyTargets
  LIBRARY DESTINATION lib ARCHIVE DESTINATION lib RUNTIME DESTINATION bin)
install(DIRECTORY include/ DESTINATION include)
