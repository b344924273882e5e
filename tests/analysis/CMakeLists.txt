# One test program per file, each against twistfit::analysis.
foreach(t torsion_fit fit_trust synthetic slip stability_regressions derived_width_and_choice derived
          rspace_waveform fit_methods_regressions hertz_fit parameters statuses)
  twistfit_add_test(test_${t} SOURCES test_${t}.cc LIBS twistfit::analysis)
endforeach()
# The residuals and Jacobian of the torsion problem against the model point by point (in the
# torsion fit's executable: one link less).
target_sources(test_torsion_fit PRIVATE test_torsion_problem.cc)
# CheckLoad's percentiles against a sort (in the derived quantities' executable: one link less).
target_sources(test_derived PRIVATE test_check_load.cc)
