// tthex Python module -- what its two files share: the array conversions,
// the progress callback, the GIL rule. The module is a front end like
// tools/: it converts arguments, calls the library and converts results;
// the rules (validation, node selection, checks) are the library's.
#pragma once

#include "core/progress.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

namespace tthex::py_module {

namespace py = pybind11;
//! An array's shape or strides (a braced list alone is ambiguous).
using Shape = std::vector<py::ssize_t>;

//! Routes the library's Progress of the stages this thread runs to a Python
//! callable(stage, fraction) while alive; with None, nothing is reported
//! (not even on a terminal). The callable runs with the GIL taken; an
//! exception it raises is kept, the callable is not called again, and
//! rethrow() raises it once the stage is over (a stage cannot be stopped
//! half-way without leaving the mesh half-changed).
class ProgressGuard {
 public:
  explicit ProgressGuard(py::object callback);
  ~ProgressGuard();
  ProgressGuard(const ProgressGuard&) = delete;
  ProgressGuard& operator=(const ProgressGuard&) = delete;
  //! Raises the callback's exception, if it raised one.
  void rethrow();

 private:
  py::object callback_;
  std::optional<py::error_already_set> error_;
  ProgressSink previous_;
};

//! Runs f() with the GIL released and progress routed to callback, then
//! raises what the callback raised.
template <class F>
auto run_stage(const py::object& callback, F&& f) {
  ProgressGuard guard(callback);
  auto result = [&] {
    py::gil_scoped_release nogil;
    return f();
  }();
  guard.rethrow();
  return result;
}

//! A float64 C-contiguous (rows, cols) copy or view of a; \throw
//! InvalidInput naming `what` unless a is a 2-D real or integer array of
//! that many columns (rows -1: any).
py::array_t<double> float_rows(const py::handle& a, py::ssize_t cols,
                               const std::string& what);
//! An int64 C-contiguous (rows, cols) array of a (cols 0: 1-D); \throw
//! InvalidInput unless a holds integers of that shape (rows -1: any).
py::array_t<std::int64_t> int_rows(const py::handle& a, py::ssize_t rows,
                                   py::ssize_t cols, const std::string& what);
//! The value as a uint32 point index; \throw InvalidInput when negative or
//! too large.
std::uint32_t index_of(std::int64_t v, const std::string& what);

void bind_meshes(py::module_& m);
void bind_stages(py::module_& m);

}  // namespace tthex::py_module
