# A project of its own that uses an installed ftquad:
#   cmake -S examples/cmake -B build-example -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-example
cmake_minimum_required(VERSION 3.25)
project(ftquad_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ftquad 0.1 REQUIRED)

add_executable(gain_check gain_check.cc)
target_link_libraries(gain_check PRIVATE ftq::core ftq::tuning ftq::verify)
