# The NAOqi client (codec, framing, TCP transport, session, ALMotion / ALVideoDevice proxies,
# NaoHead) and the simulated NAO server (over the MuJoCo head world, anv1::head). POSIX sockets
# only; no third-party networking library.
add_library(anv1_nao STATIC
  value.cpp message.cpp transport.cpp session.cpp proxies.cpp nao_head.cpp sim_server.cpp
  kinematic_backend.cpp head_world_backend.cpp fuzz_entry.cpp)
add_library(anv1::nao ALIAS anv1_nao)
set_target_properties(anv1_nao PROPERTIES EXPORT_NAME nao POSITION_INDEPENDENT_CODE ON)
target_include_directories(anv1_nao PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(anv1_nao PUBLIC anv1::evolve anv1::head Threads::Threads PRIVATE $<BUILD_INTERFACE:anv1_warnings>)
install(TARGETS anv1_nao EXPORT anv1Targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
