# anv1::plot: PNG charts (learning curves, bar charts, heat maps, confusion matrices), drawn with OpenCV.
add_library(anv1_plot STATIC plot.cpp)
add_library(anv1::plot ALIAS anv1_plot)
set_target_properties(anv1_plot PROPERTIES EXPORT_NAME plot POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_plot PUBLIC anv1::core
  PRIVATE $<BUILD_INTERFACE:anv1_warnings> anv1::imageio opencv_core opencv_imgproc)
anv1_install_component(plot anv1_plot)
