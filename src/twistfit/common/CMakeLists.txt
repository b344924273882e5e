add_library(twistfit_common cpu.cc error.cc format.cc format_lanes.cc format_writer.cc units.cc atomic_file.cc heap.cc names.cc)
add_library(twistfit::common ALIAS twistfit_common)
target_include_directories(twistfit_common PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(twistfit_common PUBLIC twistfit_flags PRIVATE twistfit_warnings fmt::fmt-header-only)
