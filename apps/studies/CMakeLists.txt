# Studies: programs that exercise the libraries on synthetic data and print reports (not tests).
if(TARGET twistfit::analysis)
  add_executable(twistfit_coverage_study coverage_study.cc)
  target_link_libraries(twistfit_coverage_study PRIVATE twistfit::analysis twistfit::model Threads::Threads
                        twistfit_warnings)
endif()
if(TARGET twistfit::analysis)
  # Uses the test suite's scene generators (tests/analysis/synthetic.h), header-only.
  add_executable(twistfit_stability_map stability_map.cc)
  target_include_directories(twistfit_stability_map PRIVATE ${PROJECT_SOURCE_DIR}/tests/analysis)
  target_link_libraries(twistfit_stability_map PRIVATE twistfit::analysis twistfit::model Threads::Threads
                        twistfit_warnings)
endif()
if(TARGET twistfit::analysis)
  # Speed against accuracy of whole fits per solver setting (issue 13); the scenes of synthetic.h.
  add_executable(twistfit_fit_methods fit_methods.cc)
  target_include_directories(twistfit_fit_methods PRIVATE ${PROJECT_SOURCE_DIR}/tests/analysis)
  target_link_libraries(twistfit_fit_methods PRIVATE twistfit::analysis twistfit::model Threads::Threads
                        twistfit_warnings)
endif()
