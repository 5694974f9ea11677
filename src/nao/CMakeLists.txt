# Placeholder until the nao module lands: an empty interface target so that the tree configures.
add_library(anv1_nao INTERFACE)
add_library(anv1::nao ALIAS anv1_nao)
set_target_properties(anv1_nao PROPERTIES EXPORT_NAME nao)
target_link_libraries(anv1_nao INTERFACE anv1::evolve)
install(TARGETS anv1_nao EXPORT anv1Targets)
