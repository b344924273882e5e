add_subdirectory(twistfit)
if(TWISTFIT_STUDIES)
  add_subdirectory(studies)
endif()
