// Bindings of the kernel's geometry: object kinds and walls, neighbour queries, the forward-cone test, collision
// times, gap seeking and the dynamic window, each as a free function over small value types (Discs, MapRect, a
// query) that check the caller's arrays and numbers once, when made.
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

std::pair<double, double> as_pair(const ei::Vec2& p) { return {p.x(), p.y()}; }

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

/// A disc moving at constant velocity (one side of time_to_collision).
struct MovingDisc {
  ei::Vec2 position, velocity;
  double radius;
};

/// The disc whose neighbours neighbours_of lists, and the one index it leaves out (-1: none).
struct NeighbourQuery {
  ei::Vec2 centre;
  double radius, gap;
  std::int32_t exclude;
};

/// Who asks nearest_in_cone (robot, heading, own bucket or -1), by which rule and against which kinds.
struct ConeQuery {
  std::int32_t robot;
  double heading;
  std::int32_t carried_bucket;
  ei::ConeRule rule;
  ei::InteractionMask mask;
};

/// Where best_evade_heading seeks a gap from, and how.
struct BestEvadeQuery {
  ei::Vec2 position;
  double heading;
  ei::BestEvadeOptions options;
};

double non_negative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) bad(std::string(name) + " must be finite and >= 0");
  return value;
}

template <class Array>
py::array_t<std::int32_t> int32_rows(const Array& rows, py::ssize_t columns) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows.size())};
  if (columns > 0) shape.push_back(columns);
  py::array_t<std::int32_t> out(shape);
  if (!rows.empty()) std::memcpy(out.mutable_data(), rows.data(), rows.size() * sizeof(rows[0]));
  return out;
}

// The value types the queries take, each checked once when made and immutable after (like Reflex).
void bind_query_types(py::module_& m) {
  py::class_<ei::MapRect>(m, "MapRect")
      .def(py::init(&map_rect), py::arg("width"), py::arg("height"))
      .def_readonly("width", &ei::MapRect::width)
      .def_readonly("height", &ei::MapRect::height)
      .def("__repr__", [](const ei::MapRect& r) {
        return fields_repr("MapRect", {{"width", py::float_(r.width)}, {"height", py::float_(r.height)}});
      });

  py::class_<Discs>(m, "Discs")
      .def(py::init(&make_discs), py::arg("centres"), py::arg("radii"))
      .def("__len__", &Discs::count);

  py::class_<MovingDisc>(m, "MovingDisc")
      .def(py::init([](std::pair<double, double> position, std::pair<double, double> velocity, double radius) {
             return MovingDisc{point_arg(position, "position"), point_arg(velocity, "velocity"),
                               non_negative(radius, "radius")};
           }),
           py::arg("position"), py::arg("velocity"), py::arg("radius"))
      .def_property_readonly("position", [](const MovingDisc& d) { return as_pair(d.position); })
      .def_property_readonly("velocity", [](const MovingDisc& d) { return as_pair(d.velocity); })
      .def_readonly("radius", &MovingDisc::radius)
      .def("__repr__", [](const MovingDisc& d) {
        return fields_repr("MovingDisc", {{"position", py::cast(as_pair(d.position))},
                                          {"velocity", py::cast(as_pair(d.velocity))},
                                          {"radius", py::float_(d.radius)}});
      });

  py::class_<NeighbourQuery>(m, "NeighbourQuery")
      .def(py::init([](std::pair<double, double> centre, double radius, double gap, std::int32_t exclude) {
             return NeighbourQuery{point_arg(centre, "centre"), non_negative(radius, "radius"),
                                   non_negative(gap, "gap"), exclude};
           }),
           py::arg("centre"), py::arg("radius"), py::arg("gap"), py::arg("exclude") = -1)
      .def_property_readonly("centre", [](const NeighbourQuery& q) { return as_pair(q.centre); })
      .def_readonly("radius", &NeighbourQuery::radius)
      .def_readonly("gap", &NeighbourQuery::gap)
      .def_readonly("exclude", &NeighbourQuery::exclude)
      .def("__repr__", [](const NeighbourQuery& q) {
        return fields_repr("NeighbourQuery", {{"centre", py::cast(as_pair(q.centre))},
                                              {"radius", py::float_(q.radius)},
                                              {"gap", py::float_(q.gap)},
                                              {"exclude", py::int_(q.exclude)}});
      });

  const ei::ConeRule cone;
  const ei::InteractionMask mask;
  py::class_<ConeQuery>(m, "ConeQuery")
      .def(py::init([](std::int32_t robot, double heading, std::int32_t carried_bucket, double half_angle,
                       double lookahead, bool walls, bool robot_interaction, bool bucket_interaction) {
             if (robot < 0) bad("robot must be >= 0 (a row of the robots' discs)");
             if (carried_bucket < -1) bad("carried_bucket must be -1 or a bucket index");
             return ConeQuery{robot, finite_arg(heading, "heading"), carried_bucket,
                              ei::ConeRule{non_negative(half_angle, "half_angle"),
                                           non_negative(lookahead, "lookahead"), walls},
                              ei::InteractionMask{robot_interaction, bucket_interaction}};
           }),
           py::arg("robot"), py::arg("heading"), py::arg("carried_bucket") = -1, py::kw_only(),
           py::arg("half_angle") = cone.half_angle, py::arg("lookahead") = cone.lookahead,
           py::arg("walls") = cone.walls, py::arg("robot_interaction") = mask.robots,
           py::arg("bucket_interaction") = mask.buckets)
      .def_readonly("robot", &ConeQuery::robot)
      .def_readonly("heading", &ConeQuery::heading)
      .def_readonly("carried_bucket", &ConeQuery::carried_bucket)
      .def_property_readonly("half_angle", [](const ConeQuery& q) { return q.rule.half_angle; })
      .def_property_readonly("lookahead", [](const ConeQuery& q) { return q.rule.lookahead; })
      .def_property_readonly("walls", [](const ConeQuery& q) { return q.rule.walls; })
      .def_property_readonly("robot_interaction", [](const ConeQuery& q) { return q.mask.robots; })
      .def_property_readonly("bucket_interaction", [](const ConeQuery& q) { return q.mask.buckets; });

  const ei::BestEvadeOptions evade;
  py::class_<BestEvadeQuery>(m, "BestEvadeQuery")
      .def(py::init([](std::pair<double, double> position, double heading, double radius, bool south_wall_quirk) {
             if (!std::isfinite(radius) || radius <= 0.0) bad("radius must be finite and > 0");
             return BestEvadeQuery{point_arg(position, "position"), finite_arg(heading, "heading"),
                                   ei::BestEvadeOptions{radius, south_wall_quirk}};
           }),
           py::arg("position"), py::arg("heading"), py::kw_only(), py::arg("radius") = evade.radius,
           py::arg("south_wall_quirk") = evade.south_wall_quirk)
      .def_property_readonly("position", [](const BestEvadeQuery& q) { return as_pair(q.position); })
      .def_readonly("heading", &BestEvadeQuery::heading)
      .def_property_readonly("radius", [](const BestEvadeQuery& q) { return q.options.radius; })
      .def_property_readonly("south_wall_quirk", [](const BestEvadeQuery& q) { return q.options.south_wall_quirk; });
}

void bind_queries(py::module_& m) {
  m.def("wrap_angle", &ei::wrap_angle, py::arg("angle"));

  m.def(
      "pairs_within",
      [](const Discs& discs, const ei::MapRect& map, double gap) {
        non_negative(gap, "gap");
        std::vector<std::array<std::int32_t, 2>> pairs;
        {
          py::gil_scoped_release release;
          pairs = ei::pairs_within(discs.centres, discs.radii, map, gap);
        }
        return int32_rows(pairs, 2);
      },
      py::arg("discs"), py::arg("map"), py::arg("gap"));

  m.def(
      "neighbours_of",
      [](const Discs& discs, const ei::MapRect& map, const NeighbourQuery& query) {
        const double max_radius = discs.count() > 0 ? discs.radii.maxCoeff() : 0.0;
        ei::NeighbourGrid grid(map, std::max(1e-6, query.gap + query.radius + max_radius));
        grid.rebuild(discs.centres);
        return int32_rows(ei::neighbours_of(grid, discs.centres, discs.radii, max_radius, query.centre, query.radius,
                                            query.gap, query.exclude),
                          0);
      },
      py::arg("discs"), py::arg("map"), py::arg("query"));

  m.def(
      "nearest_in_cone",
      [](const Discs& robots, const Discs& buckets, const ei::MapRect& map, const ConeQuery& query) {
        if (query.robot >= robots.count()) bad("query.robot must index one of the robots' discs");
        if (query.carried_bucket >= buckets.count()) bad("query.carried_bucket must be -1 or a bucket index");
        const ei::Scene scene{robots.centres, robots.radii, buckets.centres, buckets.radii, map};
        const ei::Obstacle o =
            ei::nearest_in_cone(scene, query.robot, query.heading, query.carried_bucket, query.rule, query.mask);
        return py::make_tuple(static_cast<int>(o.kind), o.index, o.distance);
      },
      py::arg("robots"), py::arg("buckets"), py::arg("map"), py::arg("query"));

  m.def(
      "time_to_collision",
      [](const MovingDisc& a, const MovingDisc& b, double horizon) {
        if (std::isnan(horizon) || horizon < 0.0) bad("horizon must be >= 0");
        return ei::time_to_collision(a.position, a.velocity, a.radius, b.position, b.velocity, b.radius, horizon);
      },
      py::arg("a"), py::arg("b"), py::arg("horizon"));

  m.def(
      "best_evade_heading",
      [](const Discs& neighbours, const ei::MapRect& map, const BestEvadeQuery& query) {
        return ei::best_evade_heading(query.position, query.heading, neighbours.centres, neighbours.radii, map,
                                      query.options);
      },
      py::arg("neighbours"), py::arg("map"), py::arg("query"));
}

void bind_dynamic_window(py::module_& m) {
  m.attr("DYNAMIC_WINDOW_MAX_CANDIDATES") = ei::kMaxDynamicWindowCandidates;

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
        return fields_repr("DynamicWindowRobot", {{"position", py::cast(as_pair(r.position))},
                                                  {"velocity", py::cast(as_pair(r.velocity))},
                                                  {"radius", py::float_(r.radius)},
                                                  {"goal", py::cast(as_pair(r.goal))}});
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
  py::class_<ei::DynamicWindowParams> window_params(m, "DynamicWindowParams");
  window_params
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
           py::arg("weight_speed") = defaults.weight_speed, py::arg("clearance_cap") = defaults.clearance_cap);
  using W = ei::DynamicWindowParams;
  readonly_fields(window_params, EI_FIELD(W, max_speed), EI_FIELD(W, max_accel), EI_FIELD(W, window),
      EI_FIELD(W, horizon), EI_FIELD(W, headings), EI_FIELD(W, speeds), EI_FIELD(W, weight_goal),
      EI_FIELD(W, weight_clearance), EI_FIELD(W, weight_speed), EI_FIELD(W, clearance_cap));

  py::class_<ei::DynamicWindowResult> window_result(m, "DynamicWindowResult");
  using R = ei::DynamicWindowResult;
  readonly_fields(window_result, EI_FIELD(R, found), EI_FIELD(R, heading), EI_FIELD(R, speed), EI_FIELD(R, score),
      EI_FIELD(R, candidates_kept));
  window_result.def("__repr__", [](const ei::DynamicWindowResult& r) {
    return fields_repr("DynamicWindowResult", {{"found", py::bool_(r.found)},
                                               {"heading", py::float_(r.heading)},
                                               {"speed", py::float_(r.speed)},
                                               {"score", py::float_(r.score)},
                                               {"candidates_kept", py::int_(r.candidates_kept)}});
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
  bind_query_types(m);
  bind_queries(m);
  bind_dynamic_window(m);
}

}  // namespace ei_bind
