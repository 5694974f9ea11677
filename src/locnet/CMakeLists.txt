# anv1::locnet: an ONNX CNN run through OpenCV's DNN module. OpenCV stays out of the public headers
# (pimpl), so consumers link it only transitively.
add_library(anv1_locnet STATIC locnet.cpp model_card.cpp eval.cpp sha256.cpp)
add_library(anv1::locnet ALIAS anv1_locnet)
set_target_properties(anv1_locnet PROPERTIES EXPORT_NAME locnet POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_locnet
  PUBLIC anv1::core
  PRIVATE $<BUILD_INTERFACE:anv1_warnings> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> anv1::imageio
          opencv_core opencv_dnn)
anv1_install_component(locnet anv1_locnet)
