# anv1::nao, the NAOqi client: codec, framing, TCP transport, session, ALMotion / ALVideoDevice
# proxies, NaoHead. POSIX sockets only; no third-party networking library, no MuJoCo, no GL.
add_library(anv1_nao STATIC value.cpp message.cpp transport.cpp session.cpp proxies.cpp nao_head.cpp)
add_library(anv1::nao ALIAS anv1_nao)
set_target_properties(anv1_nao PROPERTIES EXPORT_NAME nao POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_nao PUBLIC anv1::core PRIVATE $<BUILD_INTERFACE:anv1_warnings>)
anv1_install_component(nao anv1_nao)
