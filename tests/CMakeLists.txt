# One folder per module, mirroring the source tree.
foreach(dir tracker/model tracker/pf synth eval tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
