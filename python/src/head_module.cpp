// anv1._head: the simulated NAO head (anv1::head, MuJoCo) for Python; imported on first use only.
#include <nanobind/nanobind.h>

NB_MODULE(_head, m) { m.doc() = "The MuJoCo NAO head world with its camera."; }
