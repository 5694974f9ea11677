anv1_add_test(test_imageio SOURCES image_io_test.cpp LIBS anv1::imageio LABELS imageio)
