cmake_minimum_required(VERSION 3.25)
project(ftquad VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FTQ_NATIVE "Compile for this machine's CPU (-march=native)" ON)
option(FTQ_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FTQ_BUILD_BENCH "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Sanitizer build (docs/outputs.md#sanitizers): AddressSanitizer and UndefinedBehaviorSanitizer on
# every target, errors fatal. Under mpirun set LSAN_OPTIONS=suppressions=<src>/tests/lsan.supp for
# Open MPI's own leaks at exit.
option(FTQ_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(FTQ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FTQ_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost REQUIRED)

option(FTQ_MPI "Build the MPI engine of montecarlo/verify when MPI is found" ON)
if(FTQ_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
set(FTQ_WITH_MPI ${MPI_CXX_FOUND})

# The Python module (python/): built when pybind11 and the Python headers are found, for Debian's
# /usr/bin/python3 unless Python_EXECUTABLE says otherwise. Static libraries linked into a module
# must be position-independent.
option(FTQ_PYTHON "Build the Python module ftquad when pybind11 and python3-dev are found" ON)
set(FTQ_WITH_PYTHON OFF)
if(FTQ_PYTHON)
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module")
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(FTQ_WITH_PYTHON ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "Python module: off (needs python3-dev and python3-pybind11, see scripts/setup)")
  endif()
endif()

# Libraries, dependencies one way: core <- tuning, verify <- experiments, bench, tests.
# FTQ_SKIP_DIRS (e.g. "tuning;verify") leaves libraries out of a build, with their commands and
# tests; a developer working on one library need not build the others.
set(FTQ_SKIP_DIRS "" CACHE STRING "Library folders to leave out of the build")
add_subdirectory(core)
foreach(dir tuning verify)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST FTQ_SKIP_DIRS)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(experiments)
if(FTQ_WITH_PYTHON AND TARGET ftq::tuning AND TARGET ftq::verify)
  add_subdirectory(python)
endif()
include(cmake/ftquadInstall.cmake)
if(FTQ_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

if(FTQ_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
