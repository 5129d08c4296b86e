# ftq::verify — T_max of Lemma 4 as a report, Monte-Carlo settling times, statistics with a
# Clopper–Pearson bound, NLopt falsification and the Lyapunov check with a Ceres RBF fit; and the
# Monte-Carlo robustness studies (study files, sampler, report) behind `ftquad montecarlo` (the MPI
# engine lives with the command, experiments/ftquad/mpi_shard.h).
# Depends on ftq::core only (plus NLopt, Ceres and Boost headers); knows nothing of the command line.
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)

add_library(ftq_verify
  src/bound_report.cc
  src/settling.cc
  src/verify_options.cc
  src/settling_study.cc
  src/falsify.cc
  src/lyapunov.cc
  src/report.cc
  src/run.cc
  src/study.cc
  src/sampler.cc
  src/robustness_study.cc
)
add_library(ftq::verify ALIAS ftq_verify)
target_include_directories(ftq_verify PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:include>)
target_link_libraries(ftq_verify PUBLIC ftq::core PRIVATE NLopt::nlopt Ceres::ceres Boost::headers)
