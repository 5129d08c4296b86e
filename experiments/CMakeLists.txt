# The ftquad command and the experiments built on it.
add_library(ftq_cli STATIC ftquad/output.cc)
target_include_directories(ftq_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ftquad)
target_link_libraries(ftq_cli PUBLIC nlohmann_json::nlohmann_json)
target_compile_definitions(ftq_cli PRIVATE FTQ_SOURCE_PLOT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plot")

# Every ftquad/*_command.cc registers one subcommand (FTQ_REGISTER_COMMAND); they are compiled into
# the executable itself so that their static registrations are never dropped by the linker.
file(GLOB FTQ_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ftquad/*_command.cc)
add_executable(ftquad ftquad/main.cc ${FTQ_COMMAND_SOURCES})
target_link_libraries(ftquad PRIVATE ftq::core ftq_cli CLI11::CLI11)
foreach(lib tuning verify robustness)
  if(TARGET ftq::${lib})
    target_link_libraries(ftquad PRIVATE ftq::${lib})
  endif()
endforeach()
if(FTQ_WITH_MPI)
  target_link_libraries(ftquad PRIVATE MPI::MPI_CXX)
  target_compile_definitions(ftquad PRIVATE FTQ_WITH_MPI=1)
endif()
