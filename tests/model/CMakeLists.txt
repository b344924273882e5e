# Model tests. test_master_accuracy reads data/reference/master_curve_mp.csv
# (scripts/gen_master_reference.py) and ../shared/reference/master_curve.csv.
twistfit_add_test(test_master_accuracy SOURCES test_master_accuracy.cc LIBS twistfit::model)
twistfit_add_test(test_errata SOURCES test_errata.cc LIBS twistfit::model)
twistfit_add_test(test_model_properties SOURCES test_model_properties.cc LIBS twistfit::model)
