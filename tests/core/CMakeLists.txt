add_executable(core_tests
  plant_test.cc
  controller_test.cc
  trajectory_test.cc
  integrator_test.cc
  batch_test.cc
  scenario_test.cc
)
target_link_libraries(core_tests PRIVATE ftq::core GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE FTQ_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/experiments/scenarios"
                                             FTQ_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)
