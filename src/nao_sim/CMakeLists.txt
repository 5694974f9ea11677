# anv1::nao_sim: a qi-protocol server that plays a NAO (ServiceDirectory, ALMotion, ALVideoDevice,
# the ANV1Simulation scene service) over a SimBackend, and the kinematic backend. No MuJoCo: the
# server takes whichever backend its caller builds. Its defaults come from anv1/core/nao_spec.hpp.
add_library(anv1_nao_sim STATIC
  sim_server.cpp sim_server_config.cpp loopback.cpp dispatch.cpp service_table.cpp
  service_directory.cpp motion_service.cpp video_device_service.cpp scene_service.cpp
  kinematic_backend.cpp)
add_library(anv1::nao_sim ALIAS anv1_nao_sim)
set_target_properties(anv1_nao_sim PROPERTIES EXPORT_NAME nao_sim POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_nao_sim PUBLIC anv1::nao PRIVATE $<BUILD_INTERFACE:anv1_warnings>)
anv1_install_component(nao_sim anv1_nao_sim)

# anv1::nao_sim_mujoco: the MuJoCo head world (anv1::head) as a backend, a target of its own so that
# serving the kinematic backend needs neither MuJoCo nor OSMesa.
add_library(anv1_nao_sim_mujoco STATIC head_world_backend.cpp)
add_library(anv1::nao_sim_mujoco ALIAS anv1_nao_sim_mujoco)
set_target_properties(anv1_nao_sim_mujoco PROPERTIES EXPORT_NAME nao_sim_mujoco POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_nao_sim_mujoco PUBLIC anv1::nao_sim anv1::head
  PRIVATE $<BUILD_INTERFACE:anv1_warnings> anv1::imageio)
anv1_install_component(nao_sim_mujoco anv1_nao_sim_mujoco)
