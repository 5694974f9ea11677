# anv1::nao_sim: a qi-protocol server that plays a NAO (ServiceDirectory, ALMotion, ALVideoDevice,
# the ANV1Simulation scene service) over a backend: a kinematic stand-in, or the MuJoCo head world
# (anv1::head). Its defaults come from anv1/core/nao_spec.hpp.
add_library(anv1_nao_sim STATIC
  sim_server.cpp dispatch.cpp service_table.cpp
  service_directory.cpp motion_service.cpp video_device_service.cpp scene_service.cpp
  kinematic_backend.cpp head_world_backend.cpp)
add_library(anv1::nao_sim ALIAS anv1_nao_sim)
set_target_properties(anv1_nao_sim PROPERTIES EXPORT_NAME nao_sim POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_nao_sim PUBLIC anv1::nao anv1::head PRIVATE $<BUILD_INTERFACE:anv1_warnings> anv1::imageio)
anv1_install_component(nao_sim anv1_nao_sim)
