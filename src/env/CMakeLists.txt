# Two worlds, each its own target: Flappy Bird on Box2D (anv1::flappy) and the MuJoCo head world
# (anv1::head). anv1::env is both.
add_subdirectory(flappy)
add_subdirectory(head)
add_library(anv1_env INTERFACE)
add_library(anv1::env ALIAS anv1_env)
set_target_properties(anv1_env PROPERTIES EXPORT_NAME env)
target_link_libraries(anv1_env INTERFACE anv1::flappy anv1::head)
anv1_install_component(env anv1_env)
