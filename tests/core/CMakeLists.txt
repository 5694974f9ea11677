anv1_add_test(test_core
  SOURCES rng_test.cpp binary_test.cpp container_test.cpp files_test.cpp validate_test.cpp thread_pool_test.cpp json_text_test.cpp
  LIBS anv1::core LABELS core)
