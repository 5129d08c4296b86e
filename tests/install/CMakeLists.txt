# The installed CMake package works for a project of its own (examples/cmake).
add_test(NAME install.OutsideProjectBuildsAgainstInstalledPackage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/examples/cmake ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(install.OutsideProjectBuildsAgainstInstalledPackage PROPERTIES TIMEOUT 600)
