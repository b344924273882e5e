twistfit_add_test(test_io SOURCES
  test_io_samples.cc test_io_formats.cc test_io_bad_input.cc test_io_units.cc
  test_io_fuzz_corpus.cc test_io_encoding.cc test_io_stream.cc test_io_scan.cc test_io_plain_row.cc
  LIBS twistfit::io)
target_include_directories(test_io PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/fuzz)
# Some of these run the built binary on bad input (io_test_util.h).
add_dependencies(test_io twistfit)
# inspect / convert end to end through the built binary.
twistfit_add_test(test_io_cli CLI SOURCES test_io_cli.cc LIBS twistfit::io)
if(TARGET test_io_cli)
  target_include_directories(test_io_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
# Regression inputs of the fuzzer are replayed by test_io (FuzzCorpus.*); the libFuzzer target
# itself is built only with -DTWISTFIT_FUZZ=ON and clang.
target_compile_definitions(test_io PRIVATE TWISTFIT_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/tests/fuzz/corpus")
if(TWISTFIT_FUZZ)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/fuzz ${CMAKE_BINARY_DIR}/tests/fuzz)
endif()
