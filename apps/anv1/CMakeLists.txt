# The CLI in three parts, each compiled once:
#   anv1_command   the command layer (command/): conventions, option tables, run folders and the one
#                  resumable run unit, summary.json's header, statistics; no world, no task
#   anv1_commands  the commands (one file per subcommand, see commands.hpp) on that layer; the tests
#                  link it instead of compiling app sources
#   anv1           main.cpp: parsing and the exit codes
add_library(anv1_command STATIC command/cli.cpp command/folder_lock.cpp command/json_file.cpp command/run_folder.cpp command/summary.cpp command/statistics.cpp)
target_include_directories(anv1_command PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/command)
target_link_libraries(anv1_command PUBLIC anv1::evolve anv1::plot anv1::nao CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE anv1_warnings)

add_library(anv1_commands STATIC
  flappy.cpp flappy_run.cpp flappy_train.cpp flappy_play.cpp flappy_compare.cpp
  dataset.cpp locnet.cpp head_command.cpp head_sweep.cpp center.cpp track.cpp lifelong.cpp lifelong_report.cpp lifelong_schedule.cpp
  worker_locnet.cpp nao.cpp reproduce.cpp mpi_run.cpp)
target_include_directories(anv1_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(anv1_commands PUBLIC anv1_command anv1::evolve anv1::imageio anv1::plot anv1::env anv1::locnet
  anv1::nao anv1::nao_sim anv1::nao_sim_mujoco anv1::tasks anv1::flappy_task PRIVATE anv1_warnings)
target_compile_definitions(anv1_commands PRIVATE
  ANV1_MODELS_DIR_BUILD="${ANV1_MODELS_DIR_BUILD}" ANV1_MODELS_DIR_INSTALL="${ANV1_MODELS_DIR_INSTALL}")
# --mpi where anv1::mpi is built; without it the flag is refused with a clear line (exit 2).
if(TARGET anv1::mpi)
  target_link_libraries(anv1_commands PRIVATE anv1::mpi)
  target_compile_definitions(anv1_commands PRIVATE ANV1_HAVE_MPI=1)
endif()

# The CLI orchestrates (options, folders, summaries, reports): the hot loops are the libraries', at -O3.
# Compiled at -O1 it builds in about half the time (CLI11 2.1, header-only, is in nearly every file and
# costs 6-10 s of -O3 code generation in each); floating point is the same IEEE arithmetic at any level
# (no -ffast-math), so every number it writes is the same.
foreach(t anv1_command anv1_commands)
  target_compile_options(${t} PRIVATE $<$<NOT:$<CONFIG:Debug>>:${ANV1_ORCHESTRATION_OPT}>)
endforeach()

add_executable(anv1_cli main.cpp)
set_target_properties(anv1_cli PROPERTIES OUTPUT_NAME anv1)
target_link_libraries(anv1_cli PRIVATE anv1_warnings anv1_commands)
target_compile_options(anv1_cli PRIVATE $<$<NOT:$<CONFIG:Debug>>:${ANV1_ORCHESTRATION_OPT}>)
install(TARGETS anv1_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
