# Test suites; each folder owns its ctest registrations.
foreach(suite law liggghts postprocess cases)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
