# Google Benchmark programs (<topic>_bench.cc). Built with the project flags (FTQ_NATIVE: -march=native)
# and -O3 from the Release build type. `bench/run` builds them, runs them and writes bench/RESULTS.md.
find_package(benchmark REQUIRED)
find_package(Boost REQUIRED)  # header-only boost::numeric::odeint, the C++ baseline

foreach(topic rhs step workload batch_call)
  add_executable(${topic}_bench ${topic}_bench.cc)
  target_link_libraries(${topic}_bench PRIVATE ftq::core benchmark::benchmark)
endforeach()
target_link_libraries(step_bench PRIVATE Boost::headers)

# The front ends (tuning, Monte-Carlo study, verification) on the shipped input files.
add_executable(frontend_bench frontend_bench.cc)
target_link_libraries(frontend_bench PRIVATE ftq::tuning ftq::verify benchmark::benchmark)
target_compile_definitions(frontend_bench PRIVATE FTQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
