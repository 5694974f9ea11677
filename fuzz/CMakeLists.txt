# libFuzzer targets; they need clang (-fsanitize=fuzzer). The decoders' sources are compiled into
# the target itself so that they carry the fuzzer's coverage instrumentation whatever the global
# flags. Include from the top level with `add_subdirectory(fuzz)`; with another compiler this
# folder adds nothing. Build and run (bounded):
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DANV1_BUILD_TESTS=OFF -DANV1_BUILD_BENCH=OFF
#   ninja -C build-fuzz anv1_fuzz_decoders
#   build-fuzz/fuzz/anv1_fuzz_decoders -max_total_time=60 -rss_limit_mb=2048 -max_len=4096
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(STATUS "fuzz: skipped (libFuzzer needs clang; the compiler is ${CMAKE_CXX_COMPILER_ID})")
  return()
endif()
set(ANV1_NAO_SRC ${PROJECT_SOURCE_DIR}/src/nao)
# Every source fuzz_entry.cpp reaches: the codec, framing and the protocol's records; no sockets.
add_executable(anv1_fuzz_decoders fuzz_decoders.cpp fuzz_entry.cpp
  ${ANV1_NAO_SRC}/signature.cpp ${ANV1_NAO_SRC}/value.cpp ${ANV1_NAO_SRC}/codec.cpp
  ${ANV1_NAO_SRC}/message.cpp ${ANV1_NAO_SRC}/reply.cpp ${ANV1_NAO_SRC}/capabilities.cpp
  ${ANV1_NAO_SRC}/meta_object.cpp ${ANV1_NAO_SRC}/service_info.cpp ${ANV1_NAO_SRC}/camera.cpp
  ${ANV1_NAO_SRC}/simulation_service.cpp)
target_compile_options(anv1_fuzz_decoders PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g)
target_link_options(anv1_fuzz_decoders PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(anv1_fuzz_decoders PRIVATE anv1::core anv1_warnings)

# The JSON readers: their sources compiled in as above (each needs only the core, nlohmann and CLI11's
# headers): the schedule reader with the scene's and the rewards' names, the model card, the CLI's
# JSON files.
add_executable(anv1_fuzz_json fuzz_json.cpp fuzz_json_entry.cpp
  ${PROJECT_SOURCE_DIR}/apps/anv1/lifelong_schedule.cpp ${PROJECT_SOURCE_DIR}/apps/anv1/command/json_file.cpp
  ${PROJECT_SOURCE_DIR}/src/env/head/head_scene.cpp ${PROJECT_SOURCE_DIR}/src/tasks/reward_names.cpp
  ${PROJECT_SOURCE_DIR}/src/locnet/model_card.cpp)
target_include_directories(anv1_fuzz_json PRIVATE ${PROJECT_SOURCE_DIR}/apps/anv1 ${PROJECT_SOURCE_DIR}/apps/anv1/command
  ${PROJECT_SOURCE_DIR}/src/env/head)
target_compile_options(anv1_fuzz_json PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g)
target_link_options(anv1_fuzz_json PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(anv1_fuzz_json PRIVATE anv1::core anv1_warnings nlohmann_json::nlohmann_json CLI11::CLI11
  Eigen3::Eigen)

# The client's TLS transport: transport.cpp and tls.cpp compiled in, as above, with the framing they
# read through; OpenSSL itself is the system's, uninstrumented (its own fuzzing is OpenSSL's). A real
# TLS server of this library's plays the peer in half the inputs (a certificate made at start-up).
add_executable(anv1_fuzz_tls fuzz_tls.cpp fuzz_tls_entry.cpp
  ${ANV1_NAO_SRC}/transport.cpp ${ANV1_NAO_SRC}/tls.cpp ${ANV1_NAO_SRC}/message.cpp)
target_include_directories(anv1_fuzz_tls PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(anv1_fuzz_tls PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g)
target_link_options(anv1_fuzz_tls PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(anv1_fuzz_tls PRIVATE anv1::core anv1_warnings OpenSSL::SSL Threads::Threads)
