# Placeholder until the flappy world lands: an empty interface target so that the tree configures.
add_library(anv1_flappy INTERFACE)
add_library(anv1::flappy ALIAS anv1_flappy)
set_target_properties(anv1_flappy PROPERTIES EXPORT_NAME flappy)
target_link_libraries(anv1_flappy INTERFACE anv1::evolve)
install(TARGETS anv1_flappy EXPORT anv1Targets)
