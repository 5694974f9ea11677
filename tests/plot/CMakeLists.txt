anv1_add_test(test_plot SOURCES plot_test.cpp LIBS anv1::plot anv1::imageio LABELS plot)
