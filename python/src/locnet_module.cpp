// anv1._locnet: LocNet (anv1::locnet, OpenCV DNN) for Python.
#include <nanobind/nanobind.h>

NB_MODULE(_locnet, m) { m.doc() = "LocNet: where the object is in a camera image (3x3 grid + none)."; }
