// Bindings of the greedy world's waypoint graph: its construction from the layout's arrays, the route search,
// the nearest-waypoint query, the per-waypoint robot counts and read-only views of the counts and tie priority.
#include "arguments.hpp"

#include "waypoint_graph.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace ei_bind {
namespace {

py::array checked_1d(const py::handle& obj, const char* name, const char* what) {
  if (!py::isinstance<py::array>(obj)) bad(std::string(name) + " must be a numpy " + what + " array of shape (N,)");
  auto a = py::reinterpret_borrow<py::array>(obj);
  if (a.ndim() != 1) {
    bad(std::string(name) + " must be a numpy " + what + " array of shape (N,), got " + describe(a));
  }
  return a;
}

/// A 1-D numpy integer array of any integer dtype, as int64 values.
std::vector<std::int64_t> index_vector(const py::handle& obj, const char* name) {
  const auto a = checked_1d(obj, name, "integer");
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u') bad(std::string(name) + " must be an integer array, got " + describe(a));
  const auto values = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  return {values.data(), values.data() + values.size()};
}

std::vector<std::uint8_t> flag_vector(const py::handle& obj, const char* name) {
  const auto a = checked_1d(obj, name, "bool");
  if (!a.dtype().is(py::dtype::of<bool>())) bad(std::string(name) + " must be a bool array, got " + describe(a));
  const auto values = py::array_t<bool, py::array::c_style>::ensure(a);
  std::vector<std::uint8_t> flags(static_cast<std::size_t>(values.size()));
  for (py::ssize_t k = 0; k < values.size(); ++k) flags[static_cast<std::size_t>(k)] = values.data()[k] ? 1 : 0;
  return flags;
}

ei::WaypointGraph make_graph(const py::handle& positions, const py::handle& out_offsets,
                             const py::handle& edge_target, const py::handle& edge_weight,
                             const py::handle& is_storage, double crowding_penalty, int max_expansions,
                             std::uint64_t seed) {
  const auto xy = float_array(positions, "positions", 2);
  const auto weights = float_array(edge_weight, "edge_weight", 0);
  return ei::WaypointGraph(ei::Centres(as_centres(xy)), index_vector(out_offsets, "out_offsets"),
                           index_vector(edge_target, "edge_target"),
                           std::vector<double>(weights.data(), weights.data() + weights.size()),
                           flag_vector(is_storage, "is_storage"), crowding_penalty, max_expansions, seed);
}

}  // namespace

void bind_waypoints(py::module_& m) {
  m.attr("NO_WAYPOINT") = ei::WaypointGraph::kNoWaypoint;
  py::class_<ei::WaypointGraph> cls(m, "WaypointGraph");
  cls.def(py::init(&make_graph), py::arg("positions"), py::arg("out_offsets"), py::arg("edge_target"),
          py::arg("edge_weight"), py::arg("is_storage"), py::kw_only(),
          py::arg("crowding_penalty") = ei::WaypointGraph::kDefaultCrowdingPenalty,
          py::arg("max_expansions") = ei::WaypointGraph::kDefaultMaxExpansions, py::arg("seed") = 0)
      .def("next_waypoint", &ei::WaypointGraph::next_waypoint, py::arg("current"), py::arg("destination"),
           py::arg("carrying"))
      .def("nearest", &ei::WaypointGraph::nearest, py::arg("x"), py::arg("y"))
      .def("add_robot", &ei::WaypointGraph::add_robot, py::arg("waypoint"))
      .def("remove_robot", &ei::WaypointGraph::remove_robot, py::arg("waypoint"))
      .def("set_robot_count", &ei::WaypointGraph::set_robot_count, py::arg("waypoint"), py::arg("count"))
      .def("clear_robot_counts", &ei::WaypointGraph::clear_robot_counts)
      .def("is_storage", &ei::WaypointGraph::is_storage, py::arg("waypoint"));
  using G = ei::WaypointGraph;
  getter_properties(cls, EI_FIELD(G, waypoint_count), EI_FIELD(G, edge_count), EI_FIELD(G, crowding_penalty),
      EI_FIELD(G, max_expansions), EI_FIELD(G, seed));
  owned_views(cls, EI_FIELD(G, robot_counts), EI_FIELD(G, tie_priority));
}

}  // namespace ei_bind
