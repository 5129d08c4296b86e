add_executable(core_tests
  plant_test.cc
  controller_test.cc
  baselines_test.cc
  controller_types_test.cc
  trajectory_test.cc
  integrator_test.cc
  batch_test.cc
  zero_order_hold_test.cc
  scenario_test.cc
  fixed_time_bound_test.cc
  fast_math_test.cc
  counter_rng_test.cc
  output_files_test.cc
  statistics_test.cc
  monte_carlo_test.cc
  record_store_test.cc
)
target_link_libraries(core_tests PRIVATE ftq::core GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE FTQ_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/experiments/scenarios"
                                             FTQ_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)

# Counts heap allocations by replacing the global operator new: its own program, so that the
# replacement touches no other test.
add_executable(core_alloc_tests alloc_test.cc)
target_link_libraries(core_alloc_tests PRIVATE ftq::core GTest::gtest_main)
gtest_discover_tests(core_alloc_tests DISCOVERY_TIMEOUT 60)

# The reference path instantiated with ceres::Jet (closed_loop.h's autodiff claim). Tests may link
# Ceres; core does not.
find_package(Ceres REQUIRED)
add_executable(core_jet_tests jet_test.cc)
target_link_libraries(core_jet_tests PRIVATE ftq::core Ceres::ceres GTest::gtest_main)
gtest_discover_tests(core_jet_tests DISCOVERY_TIMEOUT 60)
