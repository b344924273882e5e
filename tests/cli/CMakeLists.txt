# Tests of the built binary (exit codes, exact messages, output columns).
twistfit_add_test(test_predict_cli SOURCES test_predict_cli.cc LIBS twistfit::model)
add_dependencies(test_predict_cli twistfit)
