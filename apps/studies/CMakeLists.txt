# Studies: programs that exercise the libraries on synthetic data and print reports (not tests).
if(TARGET twistfit::analysis)
  add_executable(twistfit_coverage_study coverage_study.cc)
  target_link_libraries(twistfit_coverage_study PRIVATE twistfit::analysis twistfit::model Threads::Threads
                        twistfit_warnings)
endif()
