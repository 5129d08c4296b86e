# The pytest suite of the Python module, one ctest entry per file, run with the module's own
# interpreter (Debian's /usr/bin/python3) from the build tree.
set(FTQ_PYTEST_ENV
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "FTQUAD_BIN=$<TARGET_FILE:ftquad>"
    "FTQ_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "MPLBACKEND=Agg")
file(GLOB FTQ_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${FTQ_PYTEST_FILES})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${FTQ_PYTEST_ENV}" TIMEOUT 600)
endforeach()
