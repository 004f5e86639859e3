// The kernel's Python module, ei_framework._kernel: each concept's bindings live in a bind_*.cpp of its own.
#include "arguments.hpp"

PYBIND11_MODULE(_kernel, m) {
  m.doc() = "ei_framework's compiled collision kernel; see _kernel.pyi for the documentation.";
  // Types used in later signatures come first, so that their docstrings name the Python types.
  ei_bind::bind_geometry(m);
  ei_bind::bind_learning(m);
  ei_bind::bind_interval_books(m);
  ei_bind::bind_fleet(m);
  ei_bind::bind_waypoints(m);
}
