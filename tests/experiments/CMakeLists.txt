# End-to-end tests of the ftquad command (exit codes, files, no NaN in outputs).

# The command's own code: the run directory (its lock and reuse rule).
add_executable(cli_tests output_dir_test.cc)
target_link_libraries(cli_tests PRIVATE ftq_cli GTest::gtest_main)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)
add_test(NAME cli.simulate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simulate_cli_test.sh $<TARGET_FILE:ftquad>
                 ${PROJECT_SOURCE_DIR}/experiments/scenarios ${CMAKE_CURRENT_BINARY_DIR}/simulate_cli)
add_test(NAME cli.bound
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bound_cli_test.sh $<TARGET_FILE:ftquad>
                 ${CMAKE_CURRENT_BINARY_DIR}/bound_cli)
add_test(NAME cli.montecarlo
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/montecarlo_cli_test.sh $<TARGET_FILE:ftquad>
                 ${CMAKE_CURRENT_BINARY_DIR}/montecarlo_cli)

# `mpirun -n 2 ftquad verify` writes the bytes of one process (samples sharded, outcomes gathered).
if(FTQ_WITH_MPI AND TARGET ftq::verify)
  add_test(NAME cli.verify.MpirunTwoRanksWriteTheBytesOfOneProcess
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_same_bytes.sh $<TARGET_FILE:ftquad>
                   ${CMAKE_CURRENT_BINARY_DIR}/verify_mpi "report.json samples.csv"
                   verify --samples 40 --seed 5 --falsify 0 --threads 1 --no-plots
                   --set simulation.t_end=3)
  set_tests_properties(cli.verify.MpirunTwoRanksWriteTheBytesOfOneProcess PROPERTIES
                       SKIP_RETURN_CODE 77 TIMEOUT 300 PROCESSORS 2)
endif()

# Outputs: manifest, reuse, full disk (a real tmpfs when mounting is permitted), kill -9, the lock.
add_test(NAME cli.outputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/outputs_cli_test.sh $<TARGET_FILE:ftquad>
                 ${CMAKE_CURRENT_BINARY_DIR}/outputs_cli)
set_tests_properties(cli.outputs PROPERTIES TIMEOUT 300)

# Bad input of every class: exit 2 within seconds, file:line or the flag, key, value, reason.
add_test(NAME cli.bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_cli_test.sh $<TARGET_FILE:ftquad>
                 ${CMAKE_CURRENT_BINARY_DIR}/bad_input_cli)
set_tests_properties(cli.bad_input PROPERTIES TIMEOUT 600)

# Seeded mutation fuzzing of the scenario, tuning, study and verify-option readers: a fixed budget
# (1000 mutants per shipped file), deterministic; bad input must be std::invalid_argument, nothing else.
if(TARGET ftq::tuning AND TARGET ftq::verify)
  add_executable(config_fuzz_tests config_fuzz_test.cc)
  target_link_libraries(config_fuzz_tests PRIVATE ftq::core ftq::tuning ftq::verify GTest::gtest_main)
  target_compile_definitions(config_fuzz_tests PRIVATE FTQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(config_fuzz_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
