twistfit_add_test(test_torsion_fit SOURCES test_torsion_fit.cc LIBS twistfit::analysis)
twistfit_add_test(test_fit_trust SOURCES test_fit_trust.cc LIBS twistfit::analysis)
twistfit_add_test(test_synthetic SOURCES test_synthetic.cc LIBS twistfit::analysis)
twistfit_add_test(test_stability_regressions SOURCES test_stability_regressions.cc LIBS twistfit::analysis)
