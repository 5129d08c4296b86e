# Install rules and the CMake package of the C++ libraries:
#   cmake --install build --prefix PREFIX
#   find_package(ftquad) in another project → ftq::core, ftq::tuning, ftq::verify
# Headers go to PREFIX/include/ftq, the static libraries to PREFIX/lib, the package files to
# PREFIX/lib/cmake/ftquad, the ftquad command to PREFIX/bin. examples/cmake/ is a project that
# uses the installed package (tests/install/ builds it against a fresh install).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(FTQ_INSTALLED_LIBRARIES)
set(FTQ_PACKAGE_EXTRA_DEPENDENCIES)
foreach(lib core tuning verify)
  if(TARGET ftq_${lib})
    set_target_properties(ftq_${lib} PROPERTIES EXPORT_NAME ${lib})
    list(APPEND FTQ_INSTALLED_LIBRARIES ftq_${lib})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${lib}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
if(TARGET ftq_tuning OR TARGET ftq_verify)
  string(APPEND FTQ_PACKAGE_EXTRA_DEPENDENCIES "find_dependency(NLopt)\nfind_dependency(Ceres)\n")
endif()

install(TARGETS ${FTQ_INSTALLED_LIBRARIES} EXPORT ftquadTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ftquad RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(FTQ_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ftquad)
install(EXPORT ftquadTargets NAMESPACE ftq:: DESTINATION ${FTQ_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ftquadConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/ftquadConfig.cmake
                              INSTALL_DESTINATION ${FTQ_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ftquadConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ftquadConfig.cmake ${PROJECT_BINARY_DIR}/ftquadConfigVersion.cmake
        DESTINATION ${FTQ_CMAKE_DIR})
