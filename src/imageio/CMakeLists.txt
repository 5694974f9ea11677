# anv1::imageio: reading, writing and resizing anv1::Image; OpenCV stays private to it.
add_library(anv1_imageio STATIC image_io.cpp image_header.cpp)
add_library(anv1::imageio ALIAS anv1_imageio)
set_target_properties(anv1_imageio PROPERTIES EXPORT_NAME imageio POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_imageio PUBLIC anv1::core
  PRIVATE $<BUILD_INTERFACE:anv1_warnings> opencv_core opencv_imgproc opencv_imgcodecs)
anv1_install_component(imageio anv1_imageio)
