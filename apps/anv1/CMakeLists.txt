# The CLI: one file per subcommand (see commands.hpp); `flappy` registers train, play and compare, each
# in its own file, on the run settings they share (flappy_run) and the statistics compare reports.
add_executable(anv1_cli
  main.cpp cli.cpp run_folder.cpp
  flappy.cpp flappy_run.cpp flappy_train.cpp flappy_play.cpp flappy_compare.cpp statistics.cpp
  dataset.cpp locnet.cpp center.cpp lifelong.cpp lifelong_schedule.cpp track.cpp worker_locnet.cpp nao.cpp reproduce.cpp mpi_run.cpp)
set_target_properties(anv1_cli PROPERTIES OUTPUT_NAME anv1)
target_link_libraries(anv1_cli PRIVATE anv1_warnings anv1::evolve anv1::imageio anv1::plot anv1::env anv1::locnet
  anv1::nao anv1::nao_sim anv1::nao_sim_mujoco anv1::tasks anv1::flappy_task CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(anv1_cli PRIVATE
  ANV1_MODELS_DIR_BUILD="${ANV1_MODELS_DIR_BUILD}" ANV1_MODELS_DIR_INSTALL="${ANV1_MODELS_DIR_INSTALL}")
# --mpi where anv1::mpi is built; without it the flag is refused with a clear line (exit 2).
if(TARGET anv1::mpi)
  target_link_libraries(anv1_cli PRIVATE anv1::mpi)
  target_compile_definitions(anv1_cli PRIVATE ANV1_HAVE_MPI=1)
endif()
install(TARGETS anv1_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
