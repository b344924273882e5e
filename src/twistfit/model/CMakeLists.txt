add_library(twistfit_model
  hertz.cc
  master_curve.cc
  master_exact.cc
  master_fast.cc
  master_lubkin.cc
  master_series.cc
  gsl_adapter.cc
  torsion.cc
  masing.cc)
add_library(twistfit::model ALIAS twistfit_model)
target_link_libraries(twistfit_model PUBLIC twistfit::common PRIVATE GSL::gsl twistfit_warnings)
