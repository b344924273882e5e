include(GoogleTest)
# ../shared beside the checkout holds the vendor samples, NIST files and the 25-digit master
# table; tests that need it FAIL with a message naming what is missing (tests/shared_data.h:
# TWISTFIT_ALLOW_MISSING_SHARED=1 makes them skip instead, except under CI).
set(TWISTFIT_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The project's shared folder")

# twistfit_add_test(NAME SOURCES... LIBS lib...)
function(twistfit_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main twistfit_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    TWISTFIT_SHARED_DIR="${TWISTFIT_SHARED_DIR}"
    TWISTFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TWISTFIT_BINARY="$<TARGET_FILE:twistfit>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

foreach(d common model io fit analysis batch cli dem)
  if((d STREQUAL "io" AND NOT TARGET twistfit::io) OR (d STREQUAL "fit" AND NOT TARGET twistfit::fit)
     OR (d STREQUAL "analysis" AND NOT TARGET twistfit::analysis) OR (d STREQUAL "batch" AND NOT TARGET twistfit::batch))
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()

# The Python route's failures (scripts/python_route.py, issue 13), pinned: the literal route's
# limit x = 3.86 with a clear error, the naive table's K = inf below kp = 1e-154 refused, and both
# routes against the 25-digit table where they work. Needs python3 with scipy and lmfit (setup.sh).
find_program(TWISTFIT_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(TWISTFIT_PYTHON3 NAMES python3)
add_test(NAME python_route_self_test COMMAND ${TWISTFIT_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/python_route.py self-test)
set_tests_properties(python_route_self_test PROPERTIES TIMEOUT 120
                     ENVIRONMENT "TWISTFIT_SHARED_DIR=${TWISTFIT_SHARED_DIR}")
