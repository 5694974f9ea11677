# anv1::evolve, the evolution core (header-only): anv1::core and Eigen, nothing else.
add_library(anv1_evolve INTERFACE)
add_library(anv1::evolve ALIAS anv1_evolve)
set_target_properties(anv1_evolve PROPERTIES EXPORT_NAME evolve)
target_link_libraries(anv1_evolve INTERFACE anv1::core Eigen3::Eigen)
anv1_install_component(evolve anv1_evolve)
