add_subdirectory(twistfit)
add_subdirectory(studies)
