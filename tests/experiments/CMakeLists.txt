# End-to-end tests of the ftquad command (exit codes, files, no NaN in outputs).
add_test(NAME cli.simulate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simulate_cli_test.sh $<TARGET_FILE:ftquad>
                 ${PROJECT_SOURCE_DIR}/experiments/scenarios ${CMAKE_CURRENT_BINARY_DIR}/simulate_cli)
