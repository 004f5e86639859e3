// Bindings of the fleet stepper: event, task, manoeuvre and reflex kinds, the Reflex type, FleetParams and the
// Fleet with its commands, stepping, queries and read-only numpy views of its state.
#include "arguments.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "fleet.hpp"

#include <algorithm>
#include <limits>
#include <optional>

namespace ei_bind {
namespace {

/// Binary layout of one event in the arrays drain_log() returns.
struct EventRecord {
  double time;
  std::int32_t robot;
  std::int8_t kind;
  std::int8_t other_kind;
  std::int32_t other;
  std::int16_t action;
};

py::array events_to_array(const std::vector<ei::Event>& events) {
  py::array_t<EventRecord> out(static_cast<py::ssize_t>(events.size()));
  auto* rows = out.mutable_data();
  for (std::size_t k = 0; k < events.size(); ++k) {
    const auto& e = events[k];
    rows[k] = EventRecord{e.time, e.robot, static_cast<std::int8_t>(e.kind), static_cast<std::int8_t>(e.other_kind),
                          e.other, e.action};
  }
  return out;
}

/// Read-write properties of FleetParams for the fields of one of its nested structs (map, cone, best_evade,
/// move_rules), flat in Python as the world config writes them.
template <class Outer>
class NestedFields {
 public:
  NestedFields(py::class_<ei::FleetParams>& cls, Outer ei::FleetParams::*outer) : cls_(cls), outer_(outer) {}

  template <class T>
  NestedFields& field(const char* name, T Outer::*inner) {
    const auto outer = outer_;
    cls_.def_property(
        name, [outer, inner](const ei::FleetParams& p) { return p.*outer.*inner; },
        [outer, inner](ei::FleetParams& p, T value) { p.*outer.*inner = value; });
    return *this;
  }

  /// Fields whose Python name is their C++ name (EI_FIELD).
  template <class... Pointers>
  NestedFields& fields(const Field<Pointers>&... inner) {
    (field(inner.name, inner.pointer), ...);
    return *this;
  }

 private:
  py::class_<ei::FleetParams>& cls_;
  Outer ei::FleetParams::*outer_;
};

/// An event kind from Python; its meaning (which kinds a call accepts) is the fleet's to check.
ei::EventKind event_kind(int value, const char* name) {
  if (value < 0 || value >= ei::kEventKinds) {
    bad(std::string(name) + " must be one of the event kinds ARRIVED .. COLLIDED (0.." +
        std::to_string(ei::kEventKinds - 1) + "), got " + std::to_string(value));
  }
  return static_cast<ei::EventKind>(value);
}

ei::Obstacle met_obstacle(int other_kind, int other) {
  if (other_kind < 0 || other_kind > static_cast<int>(ei::ObjectKind::kWall)) {
    bad("other_kind must be one of NONE, ROBOT, BUCKET, WALL, got " + std::to_string(other_kind));
  }
  return ei::Obstacle{static_cast<ei::ObjectKind>(other_kind), other, 0.0};
}

py::tuple reflex_fields(const ei::Reflex& r) {
  return py::make_tuple(static_cast<int>(r.kind), r.duration, r.speed, r.angle, r.spread);
}

ei::Reflex make_reflex(int kind, double duration_s, double speed, double angle_rad, double spread_rad) {
  const ei::Reflex reflex{ei::reflex_kind(kind), duration_s, speed, angle_rad, spread_rad};
  ei::validate_reflex(reflex);
  return reflex;
}

void bind_reflex(py::module_& m) {
  for (int k = 0; k < ei::kReflexKinds; ++k) m.attr(ei::reflex_kind_name(static_cast<ei::ReflexKind>(k))) = k;
  // Immutable, like the frozen dataclass it replaced: a reflex is checked once, when it is made.
  py::class_<ei::Reflex>(m, "Reflex")
      .def(py::init(&make_reflex), py::arg("kind"), py::arg("duration_s") = 0.0, py::arg("speed") = 0.0,
           py::arg("angle_rad") = 0.0, py::arg("spread_rad") = 0.0)
      .def_property_readonly("kind", [](const ei::Reflex& r) { return static_cast<int>(r.kind); })
      .def_readonly("duration_s", &ei::Reflex::duration)
      .def_readonly("speed", &ei::Reflex::speed)
      .def_readonly("angle_rad", &ei::Reflex::angle)
      .def_readonly("spread_rad", &ei::Reflex::spread)
      .def(
          "__eq__",
          [](const ei::Reflex& a, const ei::Reflex& b) { return reflex_fields(a).equal(reflex_fields(b)); },
          py::is_operator())
      .def("__hash__", [](const ei::Reflex& r) { return py::hash(reflex_fields(r)); })
      .def("__repr__",
           [](const ei::Reflex& r) {
             return fields_repr("Reflex", {{"", py::str(ei::reflex_kind_name(r.kind))},
                                           {"duration_s", py::float_(r.duration)},
                                           {"speed", py::float_(r.speed)},
                                           {"angle_rad", py::float_(r.angle)},
                                           {"spread_rad", py::float_(r.spread)}});
           })
      .def(py::pickle([](const ei::Reflex& r) { return reflex_fields(r); },
                      [](const py::tuple& t) {
                        if (t.size() != 5) bad("a pickled Reflex has 5 fields");
                        return make_reflex(t[0].cast<int>(), t[1].cast<double>(), t[2].cast<double>(),
                                           t[3].cast<double>(), t[4].cast<double>());
                      }));
}

const ei::TabularLearner& learner_of(const ei::Fleet& f) {
  if (f.learner() == nullptr) throw py::value_error("no kernel learner is installed (install_learner)");
  return *f.learner();
}

}  // namespace

void bind_fleet(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(EventRecord, time, robot, kind, other_kind, other, action);
  m.attr("EVENT_DTYPE") = py::dtype::of<EventRecord>();
  m.attr("TIME_SLACK") = ei::kTimeSlack;
  m.attr("ARRIVED") = static_cast<int>(ei::EventKind::kArrived);
  m.attr("COMMAND_DONE") = static_cast<int>(ei::EventKind::kCommandDone);
  m.attr("CONFLICT") = static_cast<int>(ei::EventKind::kConflict);
  m.attr("BLOCKED") = static_cast<int>(ei::EventKind::kBlocked);
  m.attr("MANOEUVRE_DONE") = static_cast<int>(ei::EventKind::kManoeuvreDone);
  m.attr("COLLIDED") = static_cast<int>(ei::EventKind::kCollided);
  m.attr("TASK_IDLE") = static_cast<int>(ei::TaskKind::kIdle);
  m.attr("TASK_MOVE_TO") = static_cast<int>(ei::TaskKind::kMoveTo);
  m.attr("TASK_DRIVE") = static_cast<int>(ei::TaskKind::kDrive);
  m.attr("TASK_HOLD") = static_cast<int>(ei::TaskKind::kHold);
  m.attr("TASK_ROUTE_TO") = static_cast<int>(ei::TaskKind::kRouteTo);
  m.attr("MANOEUVRE_NONE") = static_cast<int>(ei::ManoeuvreKind::kNone);
  m.attr("MANOEUVRE_EVADE") = static_cast<int>(ei::ManoeuvreKind::kEvade);
  m.attr("MANOEUVRE_DRIVE") = static_cast<int>(ei::ManoeuvreKind::kDrive);
  m.attr("MANOEUVRE_HOLD") = static_cast<int>(ei::ManoeuvreKind::kHold);
  m.attr("MANOEUVRE_PROCEED") = static_cast<int>(ei::ManoeuvreKind::kProceed);
  bind_reflex(m);

  py::class_<ei::FleetParams> params(m, "FleetParams");
  using P = ei::FleetParams;
  params.def(py::init<>());
  readwrite_fields(params, EI_FIELD(P, dt), EI_FIELD(P, reference_steps), EI_FIELD(P, min_step),
      EI_FIELD(P, max_step), EI_FIELD(P, max_speed), EI_FIELD(P, max_accel), EI_FIELD(P, collision_penalty),
      EI_FIELD(P, arrival_tolerance), EI_FIELD(P, evade_wait_probability), EI_FIELD(P, evade_exit_probability),
      EI_FIELD(P, reference_dt), EI_FIELD(P, conflict_commit), EI_FIELD(P, stuck_evaluations),
      EI_FIELD(P, cruise_estimate_quirk), EI_FIELD(P, float_velocity_quirk), EI_FIELD(P, quadtree_wait_quirk),
      EI_FIELD(P, robot_interaction), EI_FIELD(P, bucket_interaction), EI_FIELD(P, seed), EI_FIELD(P, stop_mask));
  // Fields of the nested structs, flat in Python.
  NestedFields(params, &ei::FleetParams::map)
      .field("width", &ei::MapRect::width)
      .field("height", &ei::MapRect::height);
  NestedFields(params, &ei::FleetParams::cone)
      .field("cone_half_angle", &ei::ConeRule::half_angle)
      .field("cone_lookahead", &ei::ConeRule::lookahead)
      .field("cone_walls", &ei::ConeRule::walls);
  NestedFields(params, &ei::FleetParams::best_evade)
      .field("evade_radius", &ei::BestEvadeOptions::radius)
      .field("south_wall_quirk", &ei::BestEvadeOptions::south_wall_quirk)
      .field("walls_alone_make_gap", &ei::BestEvadeOptions::walls_alone_make_gap);
  NestedFields(params, &ei::FleetParams::move_rules)
      .fields(EI_FIELD(ei::MoveRules, arrival_first), EI_FIELD(ei::MoveRules, commitment_evade_test_only),
          EI_FIELD(ei::MoveRules, evade_test_needs_sight), EI_FIELD(ei::MoveRules, lookahead_floor_radii),
          EI_FIELD(ei::MoveRules, horizon_floor), EI_FIELD(ei::MoveRules, stale_horizon_quirk),
          EI_FIELD(ei::MoveRules, scaled_cruise_estimate), EI_FIELD(ei::MoveRules, evade_renews_commitment),
          EI_FIELD(ei::MoveRules, evade_exit_resnaps));
  // The greedy world's driver in one call: its move rules and its walls-alone gap seeking.
  params.def("use_driver_rules", [](ei::FleetParams& p) {
    p.move_rules = ei::MoveRules::driver();
    p.best_evade.walls_alone_make_gap = true;
  });

  py::class_<ei::Fleet> fleet(m, "Fleet");
  using F = ei::Fleet;
  fleet
      .def(py::init([](const ei::FleetParams& params, const Discs& robots, const Discs& buckets) {
             map_rect(params.map.width, params.map.height);
             return ei::Fleet(params, robots.centres, robots.radii, buckets.centres, buckets.radii);
           }),
           py::arg("params"), py::arg("robots"), py::arg("buckets"))
      .def(
          "move_to", [](ei::Fleet& f, int robot, double x, double y, bool detect) { f.move_to(robot, {x, y}, detect); },
          py::arg("robot"), py::arg("x"), py::arg("y"), py::arg("detect_conflicts") = true)
      .def("drive", &ei::Fleet::drive, py::arg("robot"), py::arg("heading"), py::arg("speed"), py::arg("duration"))
      .def("hold", &ei::Fleet::hold, py::arg("robot"), py::arg("duration"))
      .def("idle", &ei::Fleet::idle, py::arg("robot"))
      .def("route_to", &ei::Fleet::route_to, py::arg("robot"), py::arg("destination"),
           py::arg("detect_conflicts") = true)
      .def(
          "set_waypoint_graph",
          [](ei::Fleet& f, ei::WaypointGraph* graph, const py::handle& positions) {
            if (graph == nullptr) {
              f.set_waypoint_graph(nullptr, ei::Centres(0, 2));
              return;
            }
            if (positions.is_none()) bad("set_waypoint_graph needs the graph's waypoint positions");
            const FloatArray xy = float_array(positions, "positions", 2);
            f.set_waypoint_graph(graph, as_centres(xy));
          },
          // The fleet keeps a pointer to the graph: the graph lives at least as long as the fleet.
          py::arg("graph").none(true), py::arg("positions") = py::none(), py::keep_alive<1, 2>())
      .def("begin_evade", &ei::Fleet::begin_evade, py::arg("robot"), py::arg("commit"))
      .def("begin_drive", &ei::Fleet::begin_drive, py::arg("robot"), py::arg("heading"), py::arg("speed"),
           py::arg("duration"))
      .def("begin_hold", &ei::Fleet::begin_hold, py::arg("robot"), py::arg("duration"))
      .def("begin_proceed", &ei::Fleet::begin_proceed, py::arg("robot"), py::arg("duration"))
      .def("end_manoeuvre", &ei::Fleet::end_manoeuvre, py::arg("robot"))
      .def(
          "set_reflex",
          [](ei::Fleet& f, int robot, int trigger, const ei::Reflex& reflex) {
            f.set_reflex(robot, event_kind(trigger, "trigger"), reflex);
          },
          py::arg("robot"), py::arg("trigger"), py::arg("reflex"))
      .def(
          "apply_reflex",
          [](ei::Fleet& f, int robot, const ei::Reflex& reflex, int other_kind, int other) {
            f.apply_reflex_now(robot, reflex, met_obstacle(other_kind, other));
          },
          py::arg("robot"), py::arg("reflex"), py::arg("other_kind") = static_cast<int>(ei::ObjectKind::kNone),
          py::arg("other") = -1)
      .def(
          "install_learner",
          [](ei::Fleet& f, const ei::LearnerParams& params, const std::vector<ei::StateFeature>& features,
             std::vector<std::array<ei::Reflex, 2>> action_reflexes, std::uint64_t seed) {
            f.install_learner(params, features, std::move(action_reflexes), seed);
          },
          py::arg("params"), py::arg("features"), py::arg("action_reflexes"), py::arg("seed"))
      .def("set_task_state", &ei::Fleet::set_task_state, py::arg("robot"), py::arg("value"))
      .def_property_readonly("has_learner", [](const ei::Fleet& f) { return f.learner() != nullptr; })
      .def(
          "learner_q",
          [](const ei::Fleet& f, int robot, int state) {
            const auto row = learner_of(f).q_row(robot, state);
            py::array_t<double> out(static_cast<py::ssize_t>(row.size()));
            std::copy(row.begin(), row.end(), out.mutable_data());
            return out;
          },
          py::arg("robot"), py::arg("state"))
      .def(
          "learner_states", [](const ei::Fleet& f, int robot) { return learner_of(f).visited_states(robot); },
          py::arg("robot"))
      .def(
          "learner_greedy", [](const ei::Fleet& f, int robot, int state) { return learner_of(f).greedy(robot, state); },
          py::arg("robot"), py::arg("state"))
      .def(
          "learner_greedy_member",
          [](const ei::Fleet& f, int robot, int cls) { return learner_of(f).greedy_member(robot, cls); },
          py::arg("robot"), py::arg("cls"))
      .def(
          "learner_class_q", [](const ei::Fleet& f, int robot) { return learner_of(f).class_q(robot); },
          py::arg("robot"))
      .def("set_aggression", &ei::Fleet::set_aggression, py::arg("robot"), py::arg("value"))
      .def("set_heading", &ei::Fleet::set_heading, py::arg("robot"), py::arg("heading"))
      .def("pickup", &ei::Fleet::pickup, py::arg("robot"), py::arg("bucket"), py::arg("reach"))
      .def("setdown", &ei::Fleet::setdown, py::arg("robot"))
      .def(
          "place_bucket", [](ei::Fleet& f, int bucket, double x, double y) { f.place_bucket(bucket, {x, y}); },
          py::arg("bucket"), py::arg("x"), py::arg("y"))
      .def(
          "advance",
          [](ei::Fleet& f, double until, double wake, double checkpoint) -> py::object {
            // Advance in slices of simulated time so that Ctrl-C interrupts even advance(inf); a slice ends at
            // a checkpoint, which shapes no step.
            constexpr double kSlice = 60.0;
            const double stop = std::min({until, wake, checkpoint});
            std::optional<ei::Event> event;
            for (;;) {
              event = f.advance(until, wake, std::min(checkpoint, f.time() + kSlice));
              if (event || f.time() >= stop - ei::kTimeSlack) break;
              if (PyErr_CheckSignals() != 0) throw py::error_already_set();
            }
            if (!event) return py::none();
            return py::make_tuple(event->time, event->robot, static_cast<int>(event->kind),
                                  static_cast<int>(event->other_kind), event->other);
          },
          py::arg("until"), py::arg("wake") = std::numeric_limits<double>::infinity(),
          py::arg("checkpoint") = std::numeric_limits<double>::infinity())
      .def("drain_log",
           [](ei::Fleet& f) {
             py::array events = events_to_array(f.log());
             f.clear_log();
             return events;
           })
      .def("clear_log", &ei::Fleet::clear_log)
      .def_property_readonly(
          "interval_books", [](ei::Fleet& f) -> ei::IntervalBooks& { return f.interval_books(); },
          py::return_value_policy::reference_internal)
      .def(
          "is_position_free",
          [](const ei::Fleet& f, int robot, double x, double y) { return f.is_position_free(robot, {x, y}); },
          py::arg("robot"), py::arg("x"), py::arg("y"))
      .def("best_evade_heading", &ei::Fleet::best_evade_heading_of, py::arg("robot"))
      .def(
          "cone_obstacle", [](const ei::Fleet& f, int robot) { const ei::Obstacle o = f.cone_obstacle_of(robot);
            return py::make_tuple(static_cast<int>(o.kind), o.index, o.distance); },
          py::arg("robot"));
  getter_properties(fleet, EI_FIELD(F, time), EI_FIELD(F, steps_taken), EI_FIELD(F, robot_count),
      EI_FIELD(F, bucket_count), EI_FIELD(F, params));
  // Read-only numpy views of the fleet state, valid while the fleet lives.
  owned_views(fleet, EI_FIELD(F, positions), EI_FIELD(F, velocities), EI_FIELD(F, headings),
      EI_FIELD(F, target_speeds), EI_FIELD(F, goals), EI_FIELD(F, frozen_until), EI_FIELD(F, distance_travelled),
      EI_FIELD(F, last_conflict_time), EI_FIELD(F, last_resume_time), EI_FIELD(F, collisions), EI_FIELD(F, carrying),
      EI_FIELD(F, task_kinds), EI_FIELD(F, manoeuvre_kinds), EI_FIELD(F, bucket_positions), EI_FIELD(F, aggression),
      EI_FIELD(F, bucket_carriers), EI_FIELD(F, robot_radii), EI_FIELD(F, bucket_radii),
      EI_FIELD(F, current_waypoints), EI_FIELD(F, route_destinations));
}

}  // namespace ei_bind
