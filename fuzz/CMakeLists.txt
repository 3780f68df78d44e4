# Fuzz targets for every parser (fuzz_targets.hpp). Always built: the replay drivers fuzz_replay_<target>,
# which run the seeds and the committed regression inputs (fuzz/regressions/<target>/) as ctest tests. With
# -DSU_BUILD_FUZZERS=ON (clang; build with -fsanitize=fuzzer-no-link,address,undefined, see test/fuzz.sh)
# also the libFuzzer programs fuzz_<target>.
set(_su_tool ${PROJECT_SOURCE_DIR}/samples/tool)
add_library(su_fuzz_targets STATIC fuzz_targets.cpp ${_su_tool}/options.cpp ${_su_tool}/table_io.cpp
            ${_su_tool}/working_volume.cpp ${_su_tool}/errors_options.cpp)
target_include_directories(su_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${_su_tool})
target_link_libraries(su_fuzz_targets PUBLIC opencv_stereo_uncertainty Threads::Threads)
target_compile_options(su_fuzz_targets PRIVATE ${SU_WARNING_FLAGS})
foreach(_t calibration covariance csvTable options)
  add_executable(fuzz_replay_${_t} fuzz_main.cpp)
  target_compile_definitions(fuzz_replay_${_t} PRIVATE SU_FUZZ_TARGET=${_t} SU_FUZZ_REPLAY)
  target_link_libraries(fuzz_replay_${_t} PRIVATE su_fuzz_targets)
  target_compile_options(fuzz_replay_${_t} PRIVATE ${SU_WARNING_FLAGS})
  if(SU_BUILD_TESTS)
    # The seeds: samples/data for the file readers (test/fuzz.sh derives their corpora from it), fuzz/seeds otherwise.
    if(_t STREQUAL "calibration" OR _t STREQUAL "covariance")
      set(_seeds ${PROJECT_SOURCE_DIR}/samples/data)
    else()
      set(_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${_t})
    endif()
    add_test(NAME fuzz_regressions_${_t}
      COMMAND fuzz_replay_${_t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${_t} ${_seeds})
    set_tests_properties(fuzz_regressions_${_t} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  if(SU_BUILD_FUZZERS)
    add_executable(fuzz_${_t} fuzz_main.cpp)
    target_compile_definitions(fuzz_${_t} PRIVATE SU_FUZZ_TARGET=${_t})
    target_link_libraries(fuzz_${_t} PRIVATE su_fuzz_targets)
    target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
