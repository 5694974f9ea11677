# Placeholder until the head world lands: an empty interface target so that the tree configures.
add_library(anv1_head INTERFACE)
add_library(anv1::head ALIAS anv1_head)
set_target_properties(anv1_head PROPERTIES EXPORT_NAME head)
target_link_libraries(anv1_head INTERFACE anv1::evolve)
install(TARGETS anv1_head EXPORT anv1Targets)
