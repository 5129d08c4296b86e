# The Python module `ftquad` (pybind11), built for the interpreter found at the top level
# (Debian's /usr/bin/python3 by default). From the build tree:
#   PYTHONPATH=build/python /usr/bin/python3 -c "import ftquad"
# and `cmake --install` puts it in PREFIX/${FTQ_PYTHON_INSTALL_DIR}.
pybind11_add_module(ftquad_python MODULE
  src/module.cc
  src/support.cc
  src/simulate_bindings.cc
  src/studies_bindings.cc
)
set_target_properties(ftquad_python PROPERTIES OUTPUT_NAME ftquad
                                               LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(ftquad_python PRIVATE ftq::core ftq::tuning ftq::verify)

# Debian's layout: PREFIX/lib/python3/dist-packages is on sys.path for /usr and /usr/local.
set(FTQ_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where cmake --install puts the module, relative to the prefix")
install(TARGETS ftquad_python LIBRARY DESTINATION ${FTQ_PYTHON_INSTALL_DIR})
