twistfit_add_test(fit_nist_test SOURCES nist_test.cc nist_problems.cc LIBS twistfit::fit Ceres::ceres)
twistfit_add_test(fit_least_squares_test SOURCES least_squares_test.cc ar1_test.cc gram_test.cc LIBS twistfit::fit Eigen3::Eigen)
twistfit_add_test(fit_solver_options_test SOURCES solver_options_test.cc nist_problems.cc LIBS twistfit::fit Ceres::ceres)
