# common: every row of the units table against its definition; atomic writes under a fault;
# the name tables and list splitting; the header rules of ARCHITECTURE.md; number printing; the heap policy.
#
# format.cc and format_lanes.cc as a CPU without SSE2 and without the lanes compiles them (arm64 and
# the rest: format.cc's portable digit writer, format_lanes.cc's #else), which the suite's x86-64
# builds never compile otherwise; their names moved to namespace twistfit_portable so the object
# links into test_common beside twistfit::common (test_format_portable.cc runs the to_chars
# comparison through it). The library's flags, not the test code's -O1: the code as shipped.
add_library(twistfit_format_portable OBJECT ${PROJECT_SOURCE_DIR}/src/twistfit/common/format.cc
                                            ${PROJECT_SOURCE_DIR}/src/twistfit/common/format_lanes.cc)
target_compile_options(twistfit_format_portable PRIVATE -U__SSE2__)
target_compile_definitions(twistfit_format_portable PRIVATE twistfit=twistfit_portable TWISTFIT_FORMAT_NO_LANES)
target_include_directories(twistfit_format_portable PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(twistfit_format_portable PRIVATE twistfit_flags twistfit_warnings fmt::fmt-header-only)

twistfit_add_test(test_common SOURCES test_units.cc test_atomic_file.cc test_architecture.cc test_names.cc test_format.cc
                  test_format_portable.cc test_heap.cc LIBS twistfit::common twistfit_format_portable)
