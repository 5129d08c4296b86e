add_executable(verify_tests
  bound_test.cc
  sampling_test.cc
  settling_test.cc
  verify_options_test.cc
  settling_study_test.cc
  falsify_test.cc
  lyapunov_test.cc
  study_test.cc
  sampler_test.cc
  robustness_study_test.cc
)
target_link_libraries(verify_tests PRIVATE ftq::verify GTest::gtest_main)
gtest_discover_tests(verify_tests DISCOVERY_TIMEOUT 60)

# The MPI engine end to end: `mpirun -n 2 ftquad montecarlo` must write the bytes of one process.
# Skipped (exit 77) when mpirun is not installed; not registered when ftquad is built without MPI.
if(FTQ_WITH_MPI AND TARGET ftquad)
  add_test(NAME montecarlo.MpirunTwoRanksWriteTheBytesOfOneProcess
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_two_ranks.sh $<TARGET_FILE:ftquad>
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_study.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_two_ranks)
  set_tests_properties(montecarlo.MpirunTwoRanksWriteTheBytesOfOneProcess PROPERTIES
                       SKIP_RETURN_CODE 77 TIMEOUT 300 PROCESSORS 2)
endif()

# Kill -9 and Ctrl-C mid-study, then --resume: the bytes of an uninterrupted run.
if(TARGET ftquad)
  add_test(NAME montecarlo.ResumeAfterAKillWritesTheBytesOfOneRun
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_resume.sh $<TARGET_FILE:ftquad>
                   ${CMAKE_CURRENT_BINARY_DIR}/montecarlo_resume 300
                   montecarlo --study ${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_study.yaml
                   --set simulation.t_end=4 --set simulation.max_position_error=0.09 --threads 1
                   --no-plots)
  add_test(NAME verify.ResumeAfterAKillWritesTheBytesOfOneRun
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_resume.sh $<TARGET_FILE:ftquad>
                   ${CMAKE_CURRENT_BINARY_DIR}/verify_resume 400
                   verify --set simulation.t_end=3 --option chunk=7 --falsify 1 --lyapunov-runs 1
                   --threads 1 --no-plots)
  set_tests_properties(montecarlo.ResumeAfterAKillWritesTheBytesOfOneRun
                       verify.ResumeAfterAKillWritesTheBytesOfOneRun PROPERTIES TIMEOUT 300)
endif()
