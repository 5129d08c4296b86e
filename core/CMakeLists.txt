# ftq::core — model, controller, trajectories, integrator, batched simulator, metrics, scenario I/O.
# Knows nothing of NLopt, Ceres, MPI or the command line (Boost headers: Sobol, erf⁻¹, incomplete beta).
add_library(ftq_core
  src/params.cc
  src/trajectory.cc
  src/kernel_params.cc
  src/simulate.cc
  src/scenario_io.cc
  src/yaml_fields.cc
  src/fixed_time_bound.cc
  src/metric_table.cc
  src/format.cc
  src/output_files.cc
  src/record_store.cc
  src/statistics.cc
  src/monte_carlo.cc
  src/result_record.cc
  src/limits.cc
)
add_library(ftq::core ALIAS ftq_core)
target_include_directories(ftq_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:include>)
target_link_libraries(ftq_core PUBLIC TBB::tbb yaml-cpp nlohmann_json::nlohmann_json PRIVATE Boost::headers)
