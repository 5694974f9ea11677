# Placeholder until the plot module lands: an empty interface target so that the tree configures.
add_library(anv1_plot INTERFACE)
add_library(anv1::plot ALIAS anv1_plot)
set_target_properties(anv1_plot PROPERTIES EXPORT_NAME plot)
target_link_libraries(anv1_plot INTERFACE anv1::evolve)
install(TARGETS anv1_plot EXPORT anv1Targets)
