# anv1::flappy: Flappy Bird on Box2D 2.4 (the world) and its OpenCV rendering for people.
add_library(anv1_flappy STATIC flappy_game.cpp flappy_render.cpp)
add_library(anv1::flappy ALIAS anv1_flappy)
set_target_properties(anv1_flappy PROPERTIES EXPORT_NAME flappy POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_flappy
  PUBLIC anv1::core
  PRIVATE $<BUILD_INTERFACE:anv1_warnings> anv1::imageio box2d::box2d opencv_core opencv_imgproc opencv_videoio)
anv1_install_component(flappy anv1_flappy)
