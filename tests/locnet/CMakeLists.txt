# LocNet: library tests (reference outputs recorded by tools/locnet/record_reference.py), the CLI, and
# the shipped model's accuracy on a set rendered by the head world's dataset generator.
anv1_add_test(test_locnet SOURCES locnet_test.cpp eval_test.cpp
  LIBS anv1::locnet anv1::imageio nlohmann_json::nlohmann_json opencv_core LABELS locnet)
anv1_add_test(test_locnet_cli SOURCES cli_test.cpp
  LIBS anv1::locnet anv1::imageio nlohmann_json::nlohmann_json LABELS "locnet;cli")
add_dependencies(test_locnet_cli anv1_cli)
anv1_add_test(test_locnet_accuracy SOURCES accuracy_test.cpp LIBS anv1::locnet anv1::head LABELS locnet)
anv1_add_test(test_locnet_train SOURCES train_export_test.cpp
  LIBS anv1::locnet anv1::imageio nlohmann_json::nlohmann_json LABELS "locnet;python;slow")
# The LocNet benchmarks' drivers (bench_locnet, bench/locnet/sweep.py) still run and agree with
# themselves; a smoke test, not a timing test.
if(ANV1_BUILD_BENCH)
  set(ANV1_VENV_PYTHON ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  add_test(NAME locnet_bench_smoke
    COMMAND sh -c "test -x '${ANV1_VENV_PYTHON}' || { echo '${ANV1_VENV_PYTHON} is missing: run tools/setup-python.sh'; exit 1; }; exec '${ANV1_VENV_PYTHON}' '${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.py' --bench '$<TARGET_FILE:bench_locnet>'")
  set_tests_properties(locnet_bench_smoke PROPERTIES LABELS "locnet;python" TIMEOUT 300)
endif()
