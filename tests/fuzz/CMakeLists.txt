# libFuzzer target (only with -DTWISTFIT_FUZZ=ON and clang; scripts/fuzz.sh does both and also
# turns TWISTFIT_SANITIZE on, so the io library is built with ASan+UBSan and coverage).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TWISTFIT_FUZZ=ON needs clang: -DCMAKE_CXX_COMPILER=clang++-14 (see scripts/fuzz.sh)")
endif()
add_executable(fuzz_reader ${CMAKE_CURRENT_LIST_DIR}/fuzz_reader.cc)
target_compile_options(fuzz_reader PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(fuzz_reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_reader PRIVATE twistfit::io)
