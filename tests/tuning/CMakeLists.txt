add_executable(tuning_tests
  tuning_spec_test.cc
  parameter_space_test.cc
  scenario_set_test.cc
  cost_test.cc
  journal_test.cc
  refine_test.cc
  tuner_test.cc
)
target_link_libraries(tuning_tests PRIVATE ftq::tuning GTest::gtest_main)
target_compile_definitions(tuning_tests PRIVATE FTQ_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
gtest_discover_tests(tuning_tests DISCOVERY_TIMEOUT 60)
