# anv1::nao, the NAOqi client: signatures, values and their codec, framing, the protocol's records
# (capability map, metaObject, ServiceInfo, camera image, the simulator's scene service), TCP
# transport (TLS for tcps:// through OpenSSL), connection, session, ALMotion / ALVideoDevice proxies,
# NaoHead. POSIX sockets and OpenSSL only; no other networking library, no MuJoCo, no GL.
add_library(anv1_nao STATIC
  signature.cpp value.cpp codec.cpp message.cpp reply.cpp
  capabilities.cpp meta_object.cpp service_info.cpp camera.cpp simulation_service.cpp
  transport.cpp tls.cpp session_options.cpp connection.cpp remote_object.cpp session.cpp
  proxies.cpp nao_head.cpp scoped_interrupt.cpp)
add_library(anv1::nao ALIAS anv1_nao)
set_target_properties(anv1_nao PROPERTIES EXPORT_NAME nao POSITION_INDEPENDENT_CODE ON)
# OpenSSL (the top level finds it) is private: no header of anv1's includes it; a static library's
# consumers link it all the same, and the package config finds it for them.
target_link_libraries(anv1_nao PUBLIC anv1::core PRIVATE OpenSSL::SSL $<BUILD_INTERFACE:anv1_warnings>)
anv1_install_component(nao anv1_nao)
