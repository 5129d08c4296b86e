include(GoogleTest)
# One test program per library folder (tests/<library>/), each registered with ctest.
foreach(dir core tuning verify experiments)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST FTQ_SKIP_DIRS)
    add_subdirectory(${dir})
  endif()
endforeach()
# The installed package, used by a project of its own.
if(TARGET ftq::tuning AND TARGET ftq::verify)
  add_subdirectory(install)
endif()
# The Python module's pytest suite.
if(TARGET ftquad_python)
  add_subdirectory(python)
endif()
