// Bindings of the kernel's geometry: object kinds and walls, neighbour queries, the forward-cone test, collision
// times, gap seeking and the dynamic window, each as a free function over arrays the caller passes.
#include "arguments.hpp"

#include <pybind11/stl.h>

#include "angles.hpp"
#include "best_evade.hpp"
#include "conflicts.hpp"
#include "dynamic_window.hpp"
#include "neighbour_grid.hpp"

#include <algorithm>
#include <array>

namespace ei_bind {
namespace {

std::string float_repr(double x) { return py::repr(py::float_(x)); }

std::pair<double, double> as_pair(const ei::Vec2& p) { return {p.x(), p.y()}; }

std::string pair_repr(const ei::Vec2& p) { return "(" + float_repr(p.x()) + ", " + float_repr(p.y()) + ")"; }

/// The robot a dynamic window is evaluated for.
struct DynamicWindowRobot {
  ei::Vec2 position, velocity, goal;
  double radius;
};

/// Discs with constant velocities, copied out of the caller's arrays once checked (obstacles of a dynamic window).
struct MovingDiscs {
  ei::Centres centres, velocities;
  Eigen::VectorXd radii;
};

void bind_constants(py::module_& m) {
  m.attr("NONE") = static_cast<int>(ei::ObjectKind::kNone);
  m.attr("ROBOT") = static_cast<int>(ei::ObjectKind::kRobot);
  m.attr("BUCKET") = static_cast<int>(ei::ObjectKind::kBucket);
  m.attr("WALL") = static_cast<int>(ei::ObjectKind::kWall);
  m.attr("WEST") = static_cast<int>(ei::Wall::kWest);
  m.attr("EAST") = static_cast<int>(ei::Wall::kEast);
  m.attr("SOUTH") = static_cast<int>(ei::Wall::kSouth);
  m.attr("NORTH") = static_cast<int>(ei::Wall::kNorth);
}

void bind_queries(py::module_& m) {
  m.def("wrap_angle", &ei::wrap_angle, py::arg("angle"));

  m.def(
      "pairs_within",
      [](const py::object& centres, const py::object& radii, double width, double height, double gap) {
        const auto discs = disc_arrays(centres, radii, "centres", "radii");
        const ei::MapRect map = map_rect(width, height);
        if (!std::isfinite(gap) || gap < 0.0) bad("gap must be finite and >= 0");
        std::vector<std::array<std::int32_t, 2>> pairs;
        {
          py::gil_scoped_release release;
          pairs = ei::pairs_within(discs.centres_map(), discs.radii_map(), map, gap);
        }
        py::array_t<std::int32_t> out({static_cast<py::ssize_t>(pairs.size()), static_cast<py::ssize_t>(2)});
        if (!pairs.empty()) std::memcpy(out.mutable_data(), pairs.data(), pairs.size() * sizeof(pairs[0]));
        return out;
      },
      py::arg("centres"), py::arg("radii"), py::arg("width"), py::arg("height"), py::arg("gap"));

  m.def(
      "neighbours_of",
      [](const py::object& centres, const py::object& radii, double width, double height, double x, double y,
         double radius, double gap, int exclude) {
        const auto discs = disc_arrays(centres, radii, "centres", "radii");
        const ei::MapRect map = map_rect(width, height);
        const ei::Vec2 p = point_arg({x, y}, "x, y");
        if (!std::isfinite(radius) || radius < 0.0) bad("radius must be finite and >= 0");
        if (!std::isfinite(gap) || gap < 0.0) bad("gap must be finite and >= 0");
        const auto cm = discs.centres_map();
        const auto rm = discs.radii_map();
        const double max_radius = rm.size() > 0 ? rm.maxCoeff() : 0.0;
        ei::NeighbourGrid grid(map, std::max(1e-6, gap + radius + max_radius));
        grid.rebuild(cm);
        const auto found = ei::neighbours_of(grid, cm, rm, max_radius, p, radius, gap, exclude);
        py::array_t<std::int32_t> out(static_cast<py::ssize_t>(found.size()));
        if (!found.empty()) std::memcpy(out.mutable_data(), found.data(), found.size() * sizeof(found[0]));
        return out;
      },
      py::arg("centres"), py::arg("radii"), py::arg("width"), py::arg("height"), py::arg("x"), py::arg("y"),
      py::arg("radius"), py::arg("gap"), py::arg("exclude") = -1);

  m.def(
      "nearest_in_cone",
      [](const py::object& robot_centres, const py::object& robot_radii, const py::object& bucket_centres,
         const py::object& bucket_radii, double width, double height, int robot, double heading, int carried_bucket,
         double half_angle, double lookahead, bool walls, bool robots, bool buckets) {
        const auto robot_discs = disc_arrays(robot_centres, robot_radii, "robot_centres", "robot_radii");
        const auto bucket_discs = disc_arrays(bucket_centres, bucket_radii, "bucket_centres", "bucket_radii");
        const ei::MapRect map = map_rect(width, height);
        if (robot < 0 || robot >= robot_discs.count()) bad("robot must index a row of robot_centres");
        if (carried_bucket < -1 || carried_bucket >= bucket_discs.count()) {
          bad("carried_bucket must be -1 or a bucket index");
        }
        finite_arg(heading, "heading");
        if (!std::isfinite(half_angle) || half_angle < 0.0) bad("half_angle must be finite and >= 0");
        if (!std::isfinite(lookahead) || lookahead < 0.0) bad("lookahead must be finite and >= 0");
        const ei::Scene scene{robot_discs.centres_map(), robot_discs.radii_map(), bucket_discs.centres_map(),
                              bucket_discs.radii_map(), map};
        const ei::ConeRule rule{half_angle, lookahead, walls};
        const ei::Obstacle o =
            ei::nearest_in_cone(scene, robot, heading, carried_bucket, rule, ei::InteractionMask{robots, buckets});
        return py::make_tuple(static_cast<int>(o.kind), o.index, o.distance);
      },
      py::arg("robot_centres"), py::arg("robot_radii"), py::arg("bucket_centres"), py::arg("bucket_radii"),
      py::arg("width"), py::arg("height"), py::arg("robot"), py::arg("heading"), py::arg("carried_bucket") = -1,
      py::arg("half_angle") = M_PI / 4.0 + 0.5, py::arg("lookahead") = 12.0, py::arg("walls") = false,
      py::arg("robots") = true, py::arg("buckets") = true);

  m.def(
      "time_to_collision",
      [](std::pair<double, double> p1, std::pair<double, double> v1, double r1, std::pair<double, double> p2,
         std::pair<double, double> v2, double r2, double horizon) {
        if (!(r1 >= 0.0) || !(r2 >= 0.0)) bad("r1 and r2 must be >= 0");
        if (std::isnan(horizon) || horizon < 0.0) bad("horizon must be >= 0");
        return ei::time_to_collision(point_arg(p1, "p1"), point_arg(v1, "v1"), finite_arg(r1, "r1"),
                                     point_arg(p2, "p2"), point_arg(v2, "v2"), finite_arg(r2, "r2"), horizon);
      },
      py::arg("p1"), py::arg("v1"), py::arg("r1"), py::arg("p2"), py::arg("v2"), py::arg("r2"), py::arg("horizon"));

  m.def(
      "best_evade_heading",
      [](double x, double y, double heading, const py::object& centres, const py::object& radii, double width,
         double height, double radius, bool quirk) {
        const auto neighbours = disc_arrays(centres, radii, "neighbour_centres", "neighbour_radii");
        const ei::MapRect map = map_rect(width, height);
        if (!std::isfinite(radius) || radius <= 0.0) bad("radius must be finite and > 0");
        return ei::best_evade_heading(point_arg({x, y}, "x, y"), finite_arg(heading, "heading"),
                                      neighbours.centres_map(), neighbours.radii_map(), map,
                                      ei::BestEvadeOptions{radius, quirk});
      },
      py::arg("x"), py::arg("y"), py::arg("heading"), py::arg("neighbour_centres"), py::arg("neighbour_radii"),
      py::arg("width"), py::arg("height"), py::arg("radius") = 12.0, py::arg("south_wall_quirk") = true);
}

void bind_dynamic_window(py::module_& m) {
  m.attr("DYNAMIC_WINDOW_MAX_CANDIDATES") = ei::kMaxDynamicWindowCandidates;

  py::class_<ei::MapRect>(m, "MapRect")
      .def(py::init(&map_rect), py::arg("width"), py::arg("height"))
      .def_readonly("width", &ei::MapRect::width)
      .def_readonly("height", &ei::MapRect::height)
      .def("__repr__", [](const ei::MapRect& r) {
        return "MapRect(width=" + float_repr(r.width) + ", height=" + float_repr(r.height) + ")";
      });

  py::class_<DynamicWindowRobot>(m, "DynamicWindowRobot")
      .def(py::init([](std::pair<double, double> position, std::pair<double, double> velocity, double radius,
                       std::pair<double, double> goal) {
             if (!std::isfinite(radius) || radius < 0.0) bad("radius must be finite and >= 0");
             return DynamicWindowRobot{point_arg(position, "position"), point_arg(velocity, "velocity"),
                                       point_arg(goal, "goal"), radius};
           }),
           py::arg("position"), py::arg("velocity"), py::arg("radius"), py::arg("goal"))
      .def_property_readonly("position", [](const DynamicWindowRobot& r) { return as_pair(r.position); })
      .def_property_readonly("velocity", [](const DynamicWindowRobot& r) { return as_pair(r.velocity); })
      .def_readonly("radius", &DynamicWindowRobot::radius)
      .def_property_readonly("goal", [](const DynamicWindowRobot& r) { return as_pair(r.goal); })
      .def("__repr__", [](const DynamicWindowRobot& r) {
        return "DynamicWindowRobot(position=" + pair_repr(r.position) + ", velocity=" + pair_repr(r.velocity) +
               ", radius=" + float_repr(r.radius) + ", goal=" + pair_repr(r.goal) + ")";
      });

  py::class_<MovingDiscs>(m, "MovingDiscs")
      .def(py::init([](const py::object& centres, const py::object& velocities, const py::object& radii) {
             const auto discs = disc_arrays(centres, radii, "centres", "radii");
             const auto v = float_array(velocities, "velocities", 2);
             if (v.shape(0) != discs.count()) bad("velocities must have one row per row of centres");
             return MovingDiscs{discs.centres_map(), as_centres(v), discs.radii_map()};
           }),
           py::arg("centres"), py::arg("velocities"), py::arg("radii"))
      .def("__len__", [](const MovingDiscs& d) { return d.radii.size(); });

  // Immutable, like Reflex: checked once, when made.
  const ei::DynamicWindowParams defaults;
  py::class_<ei::DynamicWindowParams>(m, "DynamicWindowParams")
      .def(py::init([](double max_speed, double max_accel, double window, double horizon, int headings, int speeds,
                       double weight_goal, double weight_clearance, double weight_speed, double clearance_cap) {
             const ei::DynamicWindowParams p{max_speed,   max_accel,        window,       horizon,      headings,
                                             speeds,      weight_goal,      weight_clearance, weight_speed,
                                             clearance_cap};
             ei::validate_dynamic_window(p);
             return p;
           }),
           py::kw_only(), py::arg("max_speed") = defaults.max_speed, py::arg("max_accel") = defaults.max_accel,
           py::arg("window") = defaults.window, py::arg("horizon") = defaults.horizon,
           py::arg("headings") = defaults.headings, py::arg("speeds") = defaults.speeds,
           py::arg("weight_goal") = defaults.weight_goal, py::arg("weight_clearance") = defaults.weight_clearance,
           py::arg("weight_speed") = defaults.weight_speed, py::arg("clearance_cap") = defaults.clearance_cap)
      .def_property_readonly("max_speed", [](const ei::DynamicWindowParams& p) { return p.max_speed; })
      .def_property_readonly("max_accel", [](const ei::DynamicWindowParams& p) { return p.max_accel; })
      .def_property_readonly("window", [](const ei::DynamicWindowParams& p) { return p.window; })
      .def_property_readonly("horizon", [](const ei::DynamicWindowParams& p) { return p.horizon; })
      .def_property_readonly("headings", [](const ei::DynamicWindowParams& p) { return p.headings; })
      .def_property_readonly("speeds", [](const ei::DynamicWindowParams& p) { return p.speeds; })
      .def_property_readonly("weight_goal", [](const ei::DynamicWindowParams& p) { return p.weight_goal; })
      .def_property_readonly("weight_clearance", [](const ei::DynamicWindowParams& p) { return p.weight_clearance; })
      .def_property_readonly("weight_speed", [](const ei::DynamicWindowParams& p) { return p.weight_speed; })
      .def_property_readonly("clearance_cap", [](const ei::DynamicWindowParams& p) { return p.clearance_cap; });

  py::class_<ei::DynamicWindowResult>(m, "DynamicWindowResult")
      .def_readonly("found", &ei::DynamicWindowResult::found)
      .def_readonly("heading", &ei::DynamicWindowResult::heading)
      .def_readonly("speed", &ei::DynamicWindowResult::speed)
      .def_readonly("score", &ei::DynamicWindowResult::score)
      .def_readonly("candidates_kept", &ei::DynamicWindowResult::candidates_kept)
      .def("__repr__", [](const ei::DynamicWindowResult& r) {
        return std::string("DynamicWindowResult(found=") + (r.found ? "True" : "False") +
               ", heading=" + float_repr(r.heading) + ", speed=" + float_repr(r.speed) +
               ", score=" + float_repr(r.score) + ", candidates_kept=" + std::to_string(r.candidates_kept) + ")";
      });

  m.def(
      "evaluate_dynamic_window",
      [](const DynamicWindowRobot& robot, const MovingDiscs& obstacles, const ei::MapRect& map,
         const ei::DynamicWindowParams& params) {
        // Up to a million candidates times every obstacle can take seconds: Ctrl-C is honoured between candidates.
        const auto poll = [] {
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        };
        return ei::evaluate_dynamic_window(robot.position, robot.velocity, robot.radius, robot.goal,
                                           obstacles.centres, obstacles.velocities, obstacles.radii, map, params,
                                           poll);
      },
      py::arg("robot"), py::arg("obstacles"), py::arg("map"), py::arg("params"));
}

}  // namespace

void bind_geometry(py::module_& m) {
  bind_constants(m);
  bind_queries(m);
  bind_dynamic_window(m);
}

}  // namespace ei_bind
