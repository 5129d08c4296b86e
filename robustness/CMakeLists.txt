# ftq::robustness — Monte-Carlo robustness studies: study files, sampling, statistics, reports.
# Depends on ftq::core only; the MPI engine lives with the command (experiments/ftquad/mpi_shard.h).
add_library(ftq_robustness
  src/study.cc
  src/sampler.cc
  src/statistics.cc
  src/montecarlo.cc
)
add_library(ftq::robustness ALIAS ftq_robustness)
target_include_directories(ftq_robustness PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:include>)
target_link_libraries(ftq_robustness PUBLIC ftq::core)
