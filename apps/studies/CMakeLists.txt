# Studies: programs that exercise the libraries on synthetic data and print reports (not tests).
if(TARGET twistfit::analysis)
  add_executable(twistfit_coverage_study coverage_study.cc)
  target_link_libraries(twistfit_coverage_study PRIVATE twistfit::analysis twistfit::model Threads::Threads
                        twistfit_warnings)
  # The stability map (issue 8) and the fit-method study (issue 13) use the test suite's scene
  # generators (tests/analysis/synthetic.h, header-only).
  foreach(study stability_map fit_methods)
    add_executable(twistfit_${study} ${study}.cc)
    target_include_directories(twistfit_${study} PRIVATE ${PROJECT_SOURCE_DIR}/tests/analysis)
    target_link_libraries(twistfit_${study} PRIVATE twistfit::analysis twistfit::model Threads::Threads
                          twistfit_warnings)
  endforeach()
endif()
