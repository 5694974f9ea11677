anv1_add_test(test_evolve
  SOURCES test_mlp.cpp test_operators.cpp test_resistance.cpp test_magnitude.cpp test_strategies.cpp test_loop.cpp test_io.cpp
  LIBS anv1::evolve LABELS evolve)
