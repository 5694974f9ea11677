anv1_add_test(test_evolve
  SOURCES mlp_test.cpp operators_test.cpp resistance_test.cpp magnitude_test.cpp strategies_test.cpp anv2_test.cpp recurrent_test.cpp loop_test.cpp io_test.cpp
  LIBS anv1::evolve LABELS evolve)
