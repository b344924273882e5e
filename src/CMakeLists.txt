# One library per layer: common <- model <- io <- fit. Apps link them; tests link them too.
foreach(layer common model io fit)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/twistfit/${layer}/CMakeLists.txt)
    add_subdirectory(twistfit/${layer})
  endif()
endforeach()
