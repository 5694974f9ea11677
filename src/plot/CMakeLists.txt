# PNG charts (learning curves, bar charts, heat maps) on OpenCV.
add_library(anv1_plot STATIC plot.cpp)
add_library(anv1::plot ALIAS anv1_plot)
set_target_properties(anv1_plot PROPERTIES EXPORT_NAME plot POSITION_INDEPENDENT_CODE ON)
target_include_directories(anv1_plot PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(anv1_plot PRIVATE anv1_warnings opencv_core opencv_imgproc opencv_imgcodecs)
install(TARGETS anv1_plot EXPORT anv1Targets)
