# ftq::tuning — NLopt search of the gains over batched scenario sets, Ceres refinement, cost and
# journal. Depends on ftq::core only (never on the command line).
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)

add_library(ftq_tuning
  src/tuning_spec.cc
  src/parameter_space.cc
  src/scenario_set.cc
  src/cost.cc
  src/journal.cc
  src/refine.cc
  src/tuner.cc
  src/report.cc
)
add_library(ftq::tuning ALIAS ftq_tuning)
target_include_directories(ftq_tuning PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:include>)
target_link_libraries(ftq_tuning PUBLIC ftq::core PRIVATE NLopt::nlopt Ceres::ceres)
