add_executable(verify_tests
  bound_test.cc
  sampling_test.cc
  settling_test.cc
  statistics_test.cc
  verify_options_test.cc
  monte_carlo_test.cc
  falsify_test.cc
  lyapunov_test.cc
)
target_link_libraries(verify_tests PRIVATE ftq::verify GTest::gtest_main)
gtest_discover_tests(verify_tests DISCOVERY_TIMEOUT 60)
