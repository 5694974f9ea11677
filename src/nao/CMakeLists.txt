# anv1::nao, the NAOqi client: signatures, values and their codec, framing, the protocol's records
# (capability map, metaObject, ServiceInfo, camera image, the simulator's scene service), TCP
# transport, connection, session, ALMotion / ALVideoDevice proxies, NaoHead. POSIX sockets only; no
# third-party networking library, no MuJoCo, no GL.
add_library(anv1_nao STATIC
  signature.cpp value.cpp codec.cpp message.cpp reply.cpp
  capabilities.cpp meta_object.cpp service_info.cpp camera.cpp simulation_service.cpp
  transport.cpp session_options.cpp connection.cpp remote_object.cpp session.cpp
  proxies.cpp nao_head.cpp scoped_interrupt.cpp)
add_library(anv1::nao ALIAS anv1_nao)
set_target_properties(anv1_nao PROPERTIES EXPORT_NAME nao POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_nao PUBLIC anv1::core PRIVATE $<BUILD_INTERFACE:anv1_warnings>)
anv1_install_component(nao anv1_nao)
