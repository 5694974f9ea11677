anv1_add_test(test_imageio SOURCES image_io_test.cpp image_header_test.cpp LIBS anv1::imageio opencv_core opencv_imgcodecs LABELS imageio)
