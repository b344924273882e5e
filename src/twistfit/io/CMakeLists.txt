# The ingest layer: vendor readers -> twistfit::io::Dataset (SI channels). See reader.h.
add_library(twistfit_io
  encoding.cc number.cc rows.cc columns.cc plain_row.cc velocity.cc metadata.cc read.cc
  trios.cc rheocompass.cc rspace.cc rheowin.cc csv.cc)
add_library(twistfit::io ALIAS twistfit_io)
target_include_directories(twistfit_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(twistfit_io PUBLIC twistfit::common twistfit_flags PRIVATE twistfit_warnings)
if(TWISTFIT_FUZZ)
  # Coverage feedback for libFuzzer (tests/fuzz); sanitizers come from TWISTFIT_SANITIZE.
  target_compile_options(twistfit_io PRIVATE -fsanitize=fuzzer-no-link -fno-sanitize-recover=all)
endif()
