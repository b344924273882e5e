# Tests of the built binary (exit codes, exact messages, output columns).
twistfit_add_test(test_predict_cli SOURCES test_predict_cli.cc LIBS twistfit::model)
add_dependencies(test_predict_cli twistfit)
if(TARGET twistfit::analysis)
  twistfit_add_test(test_fit_cli SOURCES test_fit_cli.cc LIBS nlohmann_json::nlohmann_json)
  add_dependencies(test_fit_cli twistfit)
endif()
