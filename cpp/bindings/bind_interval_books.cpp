// Bindings of the interval books: the sums and counts a run's summary reports, and the completed episodes
// handed to Python in one batch of numpy columns per drain.
#include "arguments.hpp"

#include <pybind11/eigen.h>

#include "interval_books.hpp"

#include <algorithm>
#include <stdexcept>

namespace ei_bind {
namespace {

/// A numpy copy of one column, as `Out` (robot indices become int64, as numpy indexes with).
template <class Out, class T>
py::array_t<Out> column(const std::vector<T>& values) {
  py::array_t<Out> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

/// A read-only numpy view of one of the books' arrays, kept alive by the books (and so by their fleet).
template <class Matrix>
void books_view(py::class_<ei::IntervalBooks>& cls, const char* name,
                const Matrix& (ei::IntervalBooks::*getter)() const) {
  cls.def_property_readonly(name, [getter](py::object self) {
    const auto& books = self.cast<const ei::IntervalBooks&>();
    return py::cast((books.*getter)(), py::return_value_policy::reference_internal, self);
  });
}

}  // namespace

void bind_interval_books(py::module_& m) {
  py::class_<ei::IntervalBooks> books(m, "IntervalBooks");
  books.def(py::init<int>(), py::arg("robots"))
      .def(
          "record",
          [](ei::IntervalBooks& b, double time, int robot, int kind, int other_kind, int action) {
            if (kind < 0 || kind >= ei::kEventKinds) bad("kind must be an event kind, got " + std::to_string(kind));
            if (other_kind < 0 || other_kind > static_cast<int>(ei::ObjectKind::kWall)) {
              bad("other_kind must be one of NONE, ROBOT, BUCKET, WALL, got " + std::to_string(other_kind));
            }
            b.record(ei::Event{finite_arg(time, "time"), robot, static_cast<ei::EventKind>(kind),
                               static_cast<ei::ObjectKind>(other_kind), -1, static_cast<std::int16_t>(action)});
          },
          py::arg("time"), py::arg("robot"), py::arg("kind"), py::arg("other_kind") = 0, py::arg("action") = -1)
      .def("restart", &ei::IntervalBooks::restart, py::arg("now"))
      .def("active_seconds", &ei::IntervalBooks::active_seconds, py::arg("now"))
      .def("passive_seconds", &ei::IntervalBooks::passive_seconds, py::arg("now"))
      .def_property_readonly("conflicts_by_kind",
                             [](const ei::IntervalBooks& b) {
                               const auto& counts = b.decisions_by_kind();
                               return column<std::int64_t>(std::vector<std::int64_t>(counts.begin(), counts.end()));
                             })
      .def_property_readonly("total_decisions", &ei::IntervalBooks::total_decisions)
      .def_property("keep_episodes", &ei::IntervalBooks::keeps_episodes, &ei::IntervalBooks::keep_episodes)
      .def(
          "drain_episodes",
          [](ei::IntervalBooks& b, double now) {
            if (!b.fault().empty()) {
              throw std::runtime_error("conflict and manoeuvre-done events do not alternate: " + b.fault());
            }
            const ei::Episodes e = b.take_episodes();
            return py::make_tuple(column<std::int64_t>(e.robot), column<double>(e.conflict_time),
                                  column<double>(e.active), column<double>(e.passive), column<std::int16_t>(e.action),
                                  b.settled(now));
          },
          py::arg("now"))
      .def_property_readonly("fault", &ei::IntervalBooks::fault)
      .def_property_readonly("robot_count", &ei::IntervalBooks::robot_count);
  books_view(books, "conflicts", &ei::IntervalBooks::conflicts);
  books_view(books, "blocked", &ei::IntervalBooks::blocked);
}

}  // namespace ei_bind
