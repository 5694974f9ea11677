# Placeholder until the locnet module lands: an empty interface target so that the tree configures.
add_library(anv1_locnet INTERFACE)
add_library(anv1::locnet ALIAS anv1_locnet)
set_target_properties(anv1_locnet PROPERTIES EXPORT_NAME locnet)
target_link_libraries(anv1_locnet INTERFACE anv1::evolve)
install(TARGETS anv1_locnet EXPORT anv1Targets)
