add_subdirectory(twistfit)
