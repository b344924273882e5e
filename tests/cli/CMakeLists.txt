# Tests of the built binary (exit codes, exact messages, output columns): CLI tests (label `cli`,
# tests/CMakeLists.txt), which the sanitizer build runs from the release build against its binary.
twistfit_add_test(test_predict_cli CLI SOURCES test_predict_cli.cc LIBS twistfit::model)
# Golden JSON of each command (tests/golden/; scripts/update_goldens.sh regenerates them).
twistfit_add_test(test_golden CLI SOURCES test_golden.cc LIBS nlohmann_json::nlohmann_json twistfit::common)
if(TARGET twistfit::io)
  twistfit_add_test(test_inspect_cli CLI SOURCES test_inspect_cli.cc LIBS nlohmann_json::nlohmann_json)
endif()
if(TARGET twistfit::analysis)
  twistfit_add_test(test_fit_cli CLI SOURCES test_fit_cli.cc LIBS nlohmann_json::nlohmann_json)
  twistfit_add_test(test_fit_report_cli CLI SOURCES test_fit_report_cli.cc LIBS nlohmann_json::nlohmann_json)
  twistfit_add_test(test_usage_cli CLI SOURCES test_usage_cli.cc)
  twistfit_add_test(test_outputs_cli CLI SOURCES test_outputs_cli.cc)
  twistfit_add_test(test_slip_cli CLI SOURCES test_slip_cli.cc LIBS nlohmann_json::nlohmann_json)
  twistfit_add_test(test_messages_cli CLI SOURCES test_messages_cli.cc)
  twistfit_add_test(test_fit_plot_cli CLI SOURCES test_fit_plot_cli.cc LIBS nlohmann_json::nlohmann_json)
  twistfit_add_test(test_fit_hertz_cli CLI SOURCES test_fit_hertz_cli.cc LIBS nlohmann_json::nlohmann_json)
endif()
# The front executable and the solver it execs (start-up, issue 14; apps/twistfit/CMakeLists.txt):
# only in the build with that layout (the sanitizer build of scripts/test.sh), so not a `cli` test.
if(TARGET twistfit-solver)
  twistfit_add_test(test_startup_cli SOURCES test_startup_cli.cc)
  target_compile_definitions(test_startup_cli PRIVATE TWISTFIT_SOLVER_BINARY="$<TARGET_FILE:twistfit-solver>"
                             TWISTFIT_CMAKE_COMMAND="${CMAKE_COMMAND}" TWISTFIT_BUILD_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(test_startup_cli twistfit)
endif()
