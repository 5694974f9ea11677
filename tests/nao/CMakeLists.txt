# The NAOqi client and the simulated NAO. "python" tests need .venv (tools/setup-python.sh): the
# real libqi (PyPI qi 3.1.5) as an independent peer.
# fuzz_replay_test feeds the libFuzzer target's entry point (fuzz/, not in the library) with any compiler.
# anv1_nao_tests serves the kinematic backend, so it links no MuJoCo; the MuJoCo backend's cases are
# anv1_nao_mujoco_tests. The tcps:// tests make their certificates with OpenSSL's API
# (tests/support/test_certificates.hpp).
anv1_add_test(anv1_nao_tests
  SOURCES codec_test.cpp message_test.cpp records_test.cpp settings_test.cpp fault_test.cpp sim_test.cpp
          sim_limits_test.cpp sim_load_test.cpp tls_test.cpp
          fuzz_replay_test.cpp ${PROJECT_SOURCE_DIR}/fuzz/fuzz_entry.cpp ${PROJECT_SOURCE_DIR}/fuzz/fuzz_tls_entry.cpp
  LIBS anv1::nao anv1::nao_sim OpenSSL::Crypto)
target_include_directories(anv1_nao_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
anv1_add_test(anv1_nao_mujoco_tests SOURCES head_world_sim_test.cpp LIBS anv1::nao anv1::nao_sim_mujoco)
anv1_add_test(anv1_nao_python_tests
  SOURCES python_peer_test.cpp
  LIBS anv1::nao anv1::nao_sim nlohmann_json::nlohmann_json OpenSSL::Crypto
  LABELS python)

# The CLI end to end (anv1 nao sim / probe) with the real libqi as a third party.
if(TARGET anv1_cli)
  set(ANV1_VENV_PYTHON ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  add_test(NAME nao_cli_sim_probe_libqi
    COMMAND sh -c "test -x '${ANV1_VENV_PYTHON}' || { echo '${ANV1_VENV_PYTHON} is missing: run tools/setup-python.sh'; exit 1; }; exec '${ANV1_VENV_PYTHON}' '${CMAKE_CURRENT_SOURCE_DIR}/peers/cli_check.py' '$<TARGET_FILE:anv1_cli>'")
  set_tests_properties(nao_cli_sim_probe_libqi PROPERTIES LABELS python TIMEOUT 120)
  # `anv1 center --robot tcps:// --ca` converging through a TLS front to a libqi session that relays
  # the simulated head (peers/center_over_tls_libqi.py): 30 to 100 s, most of it libqi's relay; left to
  # the Release pass (the TLS client is under the sanitizers in tls_test.cpp).
  add_test(NAME center_over_tls_libqi
    COMMAND sh -c "test -x '${ANV1_VENV_PYTHON}' || { echo '${ANV1_VENV_PYTHON} is missing: run tools/setup-python.sh'; exit 1; }; exec '${ANV1_VENV_PYTHON}' '${CMAKE_CURRENT_SOURCE_DIR}/peers/center_over_tls_libqi.py' '$<TARGET_FILE:anv1_cli>'")
  set_tests_properties(center_over_tls_libqi PROPERTIES LABELS "python;slow;nosanitize" TIMEOUT 240)
endif()
