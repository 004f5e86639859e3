// Python bindings of the kernel (module ei_framework._kernel). The Python-facing documentation lives in
// ei_framework/_kernel.pyi; this file only converts and checks arguments.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "best_evade.hpp"
#include "conflicts.hpp"
#include "dynamic_window.hpp"
#include "fleet.hpp"
#include "neighbour_grid.hpp"
#include "random.hpp"
#include "state_features.hpp"
#include "tabular_learner.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace py = pybind11;

namespace {

using ei::Centres;
using ei::MapRect;
using ei::Vec2;

/// Binary layout of one event in the arrays drain_log() returns.
struct EventRecord {
  double time;
  std::int32_t robot;
  std::int8_t kind;
  std::int8_t other_kind;
  std::int32_t other;
  std::int16_t action;
};

[[noreturn]] void bad(const std::string& message) { throw py::value_error(message); }

std::string describe(const py::array& a) {
  std::string shape = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
  if (a.ndim() == 1) shape += ",";
  return std::string(py::str(a.dtype())) + " array of shape " + shape + ")";
}

/// Checks a float64 array argument and returns a C-contiguous version of it (a no-op for contiguous input).
py::array_t<double, py::array::c_style> float_array(const py::handle& obj, const char* name, int columns) {
  if (!py::isinstance<py::array>(obj)) bad(std::string(name) + " must be a numpy float64 array");
  auto a = py::reinterpret_borrow<py::array>(obj);
  const bool want_2d = columns > 0;
  if (!a.dtype().is(py::dtype::of<double>()) || a.ndim() != (want_2d ? 2 : 1) ||
      (want_2d && a.shape(1) != columns)) {
    bad(std::string(name) + " must be a float64 array of shape " + (want_2d ? "(N, 2)" : "(N,)") + ", got " +
        describe(a));
  }
  auto c = py::array_t<double, py::array::c_style>::ensure(a);
  const double* data = c.data();
  for (py::ssize_t k = 0; k < c.size(); ++k) {
    if (!std::isfinite(data[k])) bad(std::string(name) + " must not contain NaN or infinite values");
  }
  return c;
}

Eigen::Map<const Centres> as_centres(const py::array_t<double, py::array::c_style>& a) {
  return {a.data(), a.shape(0), 2};
}

Eigen::Map<const Eigen::VectorXd> as_vector(const py::array_t<double, py::array::c_style>& a) {
  return {a.data(), a.shape(0)};
}

void check_radii(const py::array_t<double, py::array::c_style>& radii, py::ssize_t rows, const char* name,
                 const char* centres_name) {
  if (radii.shape(0) != rows) {
    bad(std::string(name) + " must have one entry per row of " + centres_name + " (" + std::to_string(rows) +
        "), got " + std::to_string(radii.shape(0)));
  }
  for (py::ssize_t k = 0; k < radii.size(); ++k) {
    if (radii.data()[k] < 0.0) bad(std::string(name) + " must be >= 0, got " + std::to_string(radii.data()[k]));
  }
}

MapRect map_rect(double width, double height) {
  if (!std::isfinite(width) || width <= 0.0) bad("width must be a finite number > 0 (an empty map has none)");
  if (!std::isfinite(height) || height <= 0.0) bad("height must be a finite number > 0 (an empty map has none)");
  return MapRect{width, height};
}

double finite_arg(double value, const char* name) {
  if (!std::isfinite(value)) bad(std::string(name) + " must be finite");
  return value;
}

Vec2 point_arg(const std::pair<double, double>& p, const char* name) {
  if (!std::isfinite(p.first) || !std::isfinite(p.second)) bad(std::string(name) + " must be finite");
  return {p.first, p.second};
}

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

using ReflexTuple = std::tuple<int, double, double, double, double>;  // kind, duration, speed, angle, spread

ei::Reflex reflex_arg(const ReflexTuple& t) {
  const int kind = std::get<0>(t);
  if (kind < 0 || kind > static_cast<int>(ei::ReflexKind::kAggression)) {
    bad("kind must be one of the REFLEX_* constants (0.." + std::to_string(static_cast<int>(ei::ReflexKind::kAggression)) +
        "), got " + std::to_string(kind));
  }
  return ei::Reflex{static_cast<ei::ReflexKind>(kind), std::get<1>(t), std::get<2>(t), std::get<3>(t), std::get<4>(t)};
}

const ei::TabularLearner& learner_of(const ei::Fleet& f) {
  if (f.learner() == nullptr) throw py::value_error("no kernel learner is installed (install_learner)");
  return *f.learner();
}

py::tuple obstacle_tuple(const ei::Obstacle& o) {
  return py::make_tuple(static_cast<int>(o.kind), o.index, o.distance);
}

// Read-only numpy views into the fleet's own arrays, kept alive by the fleet object.
template <class Getter>
auto view(Getter getter) {
  return py::cpp_function(
      [getter](py::object self) {
        const ei::Fleet& fleet = self.cast<const ei::Fleet&>();
        const auto& matrix = getter(fleet);
        return py::cast(matrix, py::return_value_policy::reference_internal, self);
      });
}

}  // namespace

PYBIND11_MODULE(_kernel, m) {
  m.doc() = "ei_framework's compiled collision kernel; see _kernel.pyi for the documentation.";
  PYBIND11_NUMPY_DTYPE(EventRecord, time, robot, kind, other_kind, other, action);
  m.attr("EVENT_DTYPE") = py::dtype::of<EventRecord>();
  m.attr("TIME_SLACK") = ei::kTimeSlack;

  m.attr("ARRIVED") = static_cast<int>(ei::EventKind::kArrived);
  m.attr("COMMAND_DONE") = static_cast<int>(ei::EventKind::kCommandDone);
  m.attr("CONFLICT") = static_cast<int>(ei::EventKind::kConflict);
  m.attr("BLOCKED") = static_cast<int>(ei::EventKind::kBlocked);
  m.attr("MANOEUVRE_DONE") = static_cast<int>(ei::EventKind::kManoeuvreDone);
  m.attr("COLLIDED") = static_cast<int>(ei::EventKind::kCollided);
  m.attr("NONE") = static_cast<int>(ei::ObjectKind::kNone);
  m.attr("ROBOT") = static_cast<int>(ei::ObjectKind::kRobot);
  m.attr("BUCKET") = static_cast<int>(ei::ObjectKind::kBucket);
  m.attr("WALL") = static_cast<int>(ei::ObjectKind::kWall);
  m.attr("WEST") = static_cast<int>(ei::Wall::kWest);
  m.attr("EAST") = static_cast<int>(ei::Wall::kEast);
  m.attr("SOUTH") = static_cast<int>(ei::Wall::kSouth);
  m.attr("NORTH") = static_cast<int>(ei::Wall::kNorth);
  m.attr("TASK_IDLE") = static_cast<int>(ei::TaskKind::kIdle);
  m.attr("TASK_MOVE_TO") = static_cast<int>(ei::TaskKind::kMoveTo);
  m.attr("TASK_DRIVE") = static_cast<int>(ei::TaskKind::kDrive);
  m.attr("TASK_HOLD") = static_cast<int>(ei::TaskKind::kHold);
  m.attr("MANOEUVRE_NONE") = static_cast<int>(ei::ManoeuvreKind::kNone);
  m.attr("MANOEUVRE_EVADE") = static_cast<int>(ei::ManoeuvreKind::kEvade);
  m.attr("MANOEUVRE_DRIVE") = static_cast<int>(ei::ManoeuvreKind::kDrive);
  m.attr("MANOEUVRE_HOLD") = static_cast<int>(ei::ManoeuvreKind::kHold);
  m.attr("MANOEUVRE_PROCEED") = static_cast<int>(ei::ManoeuvreKind::kProceed);
  m.attr("REFLEX_ASK") = static_cast<int>(ei::ReflexKind::kAsk);
  m.attr("REFLEX_EVADE") = static_cast<int>(ei::ReflexKind::kEvade);
  m.attr("REFLEX_DRIVE_RELATIVE") = static_cast<int>(ei::ReflexKind::kDriveRelative);
  m.attr("REFLEX_DRIVE_ABSOLUTE") = static_cast<int>(ei::ReflexKind::kDriveAbsolute);
  m.attr("REFLEX_DRIVE_BEST_EVADE") = static_cast<int>(ei::ReflexKind::kDriveBestEvade);
  m.attr("REFLEX_HOLD") = static_cast<int>(ei::ReflexKind::kHold);
  m.attr("REFLEX_PROCEED") = static_cast<int>(ei::ReflexKind::kProceed);
  m.attr("REFLEX_AGGRESSION") = static_cast<int>(ei::ReflexKind::kAggression);

  m.attr("FEATURE_POSITION") = static_cast<int>(ei::FeatureKind::kPosition);
  m.attr("FEATURE_HEADING") = static_cast<int>(ei::FeatureKind::kHeading);
  m.attr("FEATURE_TASK") = static_cast<int>(ei::FeatureKind::kTask);

  py::class_<ei::Random>(m, "Random")
      .def(py::init<std::uint64_t>(), py::arg("seed"))
      .def("random", [](ei::Random& r) { return r.uniform(); })
      .def(
          "randrange",
          [](ei::Random& r, std::int64_t n) {
            if (n <= 0) bad("empty range for randrange(" + std::to_string(n) + ")");
            return static_cast<std::int64_t>(r.index(static_cast<std::uint64_t>(n)));
          },
          py::arg("n"));

  py::class_<ei::StateFeature>(m, "StateFeature")
      .def_static("position", &ei::StateFeature::position, py::arg("x_cells"), py::arg("y_cells"), py::arg("width"),
                  py::arg("height"))
      .def_static("heading", &ei::StateFeature::heading, py::arg("bins"))
      .def_static("task", &ei::StateFeature::task, py::arg("values"))
      .def_property_readonly("kind", [](const ei::StateFeature& f) { return static_cast<int>(f.kind); })
      .def_property_readonly("size", &ei::StateFeature::size)
      .def(
          "value",
          [](const ei::StateFeature& f, double x, double y, double heading, int task) {
            return f.value({x, y}, heading, task);
          },
          py::arg("x"), py::arg("y"), py::arg("heading"), py::arg("task"));

  py::class_<ei::FleetParams>(m, "FleetParams")
      .def(py::init<>())
      .def_property(
          "width", [](const ei::FleetParams& p) { return p.map.width; },
          [](ei::FleetParams& p, double v) { p.map.width = v; })
      .def_property(
          "height", [](const ei::FleetParams& p) { return p.map.height; },
          [](ei::FleetParams& p, double v) { p.map.height = v; })
      .def_readwrite("dt", &ei::FleetParams::dt)
      .def_readwrite("reference_steps", &ei::FleetParams::reference_steps)
      .def_readwrite("min_step", &ei::FleetParams::min_step)
      .def_readwrite("max_step", &ei::FleetParams::max_step)
      .def_readwrite("max_speed", &ei::FleetParams::max_speed)
      .def_readwrite("max_accel", &ei::FleetParams::max_accel)
      .def_readwrite("collision_penalty", &ei::FleetParams::collision_penalty)
      .def_readwrite("arrival_tolerance", &ei::FleetParams::arrival_tolerance)
      .def_property(
          "cone_half_angle", [](const ei::FleetParams& p) { return p.cone.half_angle; },
          [](ei::FleetParams& p, double v) { p.cone.half_angle = v; })
      .def_property(
          "cone_lookahead", [](const ei::FleetParams& p) { return p.cone.lookahead; },
          [](ei::FleetParams& p, double v) { p.cone.lookahead = v; })
      .def_property(
          "cone_walls", [](const ei::FleetParams& p) { return p.cone.walls; },
          [](ei::FleetParams& p, bool v) { p.cone.walls = v; })
      .def_property(
          "evade_radius", [](const ei::FleetParams& p) { return p.best_evade.radius; },
          [](ei::FleetParams& p, double v) { p.best_evade.radius = v; })
      .def_property(
          "south_wall_quirk", [](const ei::FleetParams& p) { return p.best_evade.south_wall_quirk; },
          [](ei::FleetParams& p, bool v) { p.best_evade.south_wall_quirk = v; })
      .def_readwrite("evade_wait_probability", &ei::FleetParams::evade_wait_probability)
      .def_readwrite("evade_exit_probability", &ei::FleetParams::evade_exit_probability)
      .def_readwrite("reference_dt", &ei::FleetParams::reference_dt)
      .def_readwrite("stuck_evaluations", &ei::FleetParams::stuck_evaluations)
      .def_readwrite("cruise_estimate_quirk", &ei::FleetParams::cruise_estimate_quirk)
      .def_readwrite("float_velocity_quirk", &ei::FleetParams::float_velocity_quirk)
      .def_readwrite("quadtree_wait_quirk", &ei::FleetParams::quadtree_wait_quirk)
      .def_readwrite("robot_interaction", &ei::FleetParams::robot_interaction)
      .def_readwrite("bucket_interaction", &ei::FleetParams::bucket_interaction)
      .def_readwrite("seed", &ei::FleetParams::seed)
      .def_readwrite("stop_mask", &ei::FleetParams::stop_mask);

  py::class_<ei::Fleet> fleet(m, "Fleet");
  fleet
      .def(py::init([](const ei::FleetParams& params, const py::object& robot_centres, const py::object& robot_radii,
                       const py::object& bucket_centres, const py::object& bucket_radii) {
             map_rect(params.map.width, params.map.height);
             auto rc = float_array(robot_centres, "robot_centres", 2);
             auto rr = float_array(robot_radii, "robot_radii", 0);
             auto bc = float_array(bucket_centres, "bucket_centres", 2);
             auto br = float_array(bucket_radii, "bucket_radii", 0);
             check_radii(rr, rc.shape(0), "robot_radii", "robot_centres");
             check_radii(br, bc.shape(0), "bucket_radii", "bucket_centres");
             return ei::Fleet(params, as_centres(rc), as_vector(rr), as_centres(bc), as_vector(br));
           }),
           py::arg("params"), py::arg("robot_centres"), py::arg("robot_radii"), py::arg("bucket_centres"),
           py::arg("bucket_radii"))
      .def(
          "move_to", [](ei::Fleet& f, int robot, double x, double y, bool detect) { f.move_to(robot, {x, y}, detect); },
          py::arg("robot"), py::arg("x"), py::arg("y"), py::arg("detect_conflicts") = true)
      .def("drive", &ei::Fleet::drive, py::arg("robot"), py::arg("heading"), py::arg("speed"), py::arg("duration"))
      .def("hold", &ei::Fleet::hold, py::arg("robot"), py::arg("duration"))
      .def("idle", &ei::Fleet::idle, py::arg("robot"))
      .def("begin_evade", &ei::Fleet::begin_evade, py::arg("robot"), py::arg("commit"))
      .def("begin_drive", &ei::Fleet::begin_drive, py::arg("robot"), py::arg("heading"), py::arg("speed"),
           py::arg("duration"))
      .def("begin_hold", &ei::Fleet::begin_hold, py::arg("robot"), py::arg("duration"))
      .def("begin_proceed", &ei::Fleet::begin_proceed, py::arg("robot"), py::arg("duration"))
      .def("end_manoeuvre", &ei::Fleet::end_manoeuvre, py::arg("robot"))
      .def(
          "set_reflex",
          [](ei::Fleet& f, int robot, int trigger, int kind, double duration, double speed, double angle,
             double spread) {
            if (kind < 0 || kind > static_cast<int>(ei::ReflexKind::kAggression)) {
              bad("kind must be one of the REFLEX_* constants (0.." +
                  std::to_string(static_cast<int>(ei::ReflexKind::kAggression)) + "), got " + std::to_string(kind));
            }
            f.set_reflex(robot, static_cast<ei::EventKind>(trigger),
                         ei::Reflex{static_cast<ei::ReflexKind>(kind), duration, speed, angle, spread});
          },
          py::arg("robot"), py::arg("trigger"), py::arg("kind"), py::arg("duration") = 0.0, py::arg("speed") = 0.0,
          py::arg("angle") = 0.0, py::arg("spread") = 0.0)
      .def(
          "apply_reflex",
          [](ei::Fleet& f, int robot, int kind, double duration, double speed, double angle, double spread,
             int other_kind, int other) {
            if (other_kind < 0 || other_kind > static_cast<int>(ei::ObjectKind::kWall)) {
              bad("other_kind must be one of NONE, ROBOT, BUCKET, WALL, got " + std::to_string(other_kind));
            }
            if (kind <= static_cast<int>(ei::ReflexKind::kAsk) || kind > static_cast<int>(ei::ReflexKind::kAggression)) {
              bad("kind must be one of the REFLEX_* manoeuvre constants (1.." +
                  std::to_string(static_cast<int>(ei::ReflexKind::kAggression)) + "), got " + std::to_string(kind));
            }
            f.apply_reflex_now(robot, ei::Reflex{static_cast<ei::ReflexKind>(kind), duration, speed, angle, spread},
                               ei::Obstacle{static_cast<ei::ObjectKind>(other_kind), other, 0.0});
          },
          py::arg("robot"), py::arg("kind"), py::arg("duration") = 0.0, py::arg("speed") = 0.0,
          py::arg("angle") = 0.0, py::arg("spread") = 0.0, py::arg("other_kind") = 0, py::arg("other") = -1)
      .def(
          "install_learner",
          [](ei::Fleet& f, double rho, double epsilon, double gamma, bool multistate,
             const std::vector<ei::StateFeature>& features, const std::vector<ReflexTuple>& conflict_reflexes,
             const std::vector<ReflexTuple>& blocked_reflexes, std::uint64_t seed) {
            if (conflict_reflexes.size() != blocked_reflexes.size()) {
              bad("conflict_reflexes and blocked_reflexes must have one entry per action");
            }
            std::vector<std::array<ei::Reflex, 2>> reflexes;
            for (std::size_t a = 0; a < conflict_reflexes.size(); ++a) {
              reflexes.push_back({reflex_arg(conflict_reflexes[a]), reflex_arg(blocked_reflexes[a])});
            }
            f.install_learner(ei::LearnerParams{rho, epsilon, gamma, multistate}, features, std::move(reflexes), seed);
          },
          py::arg("rho"), py::arg("epsilon"), py::arg("gamma"), py::arg("multistate"), py::arg("features"),
          py::arg("conflict_reflexes"), py::arg("blocked_reflexes"), py::arg("seed"))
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
      .def(
          "is_position_free",
          [](const ei::Fleet& f, int robot, double x, double y) { return f.is_position_free(robot, {x, y}); },
          py::arg("robot"), py::arg("x"), py::arg("y"))
      .def("best_evade_heading", &ei::Fleet::best_evade_heading_of, py::arg("robot"))
      .def(
          "cone_obstacle", [](const ei::Fleet& f, int robot) { return obstacle_tuple(f.cone_obstacle_of(robot)); },
          py::arg("robot"))
      .def_property_readonly("time", &ei::Fleet::time)
      .def_property_readonly("steps_taken", &ei::Fleet::steps_taken)
      .def_property_readonly("robot_count", &ei::Fleet::robot_count)
      .def_property_readonly("bucket_count", &ei::Fleet::bucket_count)
      .def_property_readonly("params", &ei::Fleet::params);
  fleet.def_property_readonly("positions", view([](const ei::Fleet& f) -> const auto& { return f.positions(); }))
      .def_property_readonly("velocities", view([](const ei::Fleet& f) -> const auto& { return f.velocities(); }))
      .def_property_readonly("headings", view([](const ei::Fleet& f) -> const auto& { return f.headings(); }))
      .def_property_readonly("target_speeds",
                             view([](const ei::Fleet& f) -> const auto& { return f.target_speeds(); }))
      .def_property_readonly("goals", view([](const ei::Fleet& f) -> const auto& { return f.goals(); }))
      .def_property_readonly("frozen_until", view([](const ei::Fleet& f) -> const auto& { return f.frozen_until(); }))
      .def_property_readonly("distance_travelled",
                             view([](const ei::Fleet& f) -> const auto& { return f.distance_travelled(); }))
      .def_property_readonly("last_conflict_time",
                             view([](const ei::Fleet& f) -> const auto& { return f.last_conflict_time(); }))
      .def_property_readonly("last_resume_time",
                             view([](const ei::Fleet& f) -> const auto& { return f.last_resume_time(); }))
      .def_property_readonly("collisions", view([](const ei::Fleet& f) -> const auto& { return f.collisions(); }))
      .def_property_readonly("carrying", view([](const ei::Fleet& f) -> const auto& { return f.carrying(); }))
      .def_property_readonly("task_kinds", view([](const ei::Fleet& f) -> const auto& { return f.task_kinds(); }))
      .def_property_readonly("manoeuvre_kinds",
                             view([](const ei::Fleet& f) -> const auto& { return f.manoeuvre_kinds(); }))
      .def_property_readonly("bucket_positions",
                             view([](const ei::Fleet& f) -> const auto& { return f.bucket_positions(); }))
      .def_property_readonly("aggression", view([](const ei::Fleet& f) -> const auto& { return f.aggression(); }))
      .def_property_readonly("bucket_carriers",
                             view([](const ei::Fleet& f) -> const auto& { return f.bucket_carriers(); }))
      .def_property_readonly("robot_radii", view([](const ei::Fleet& f) -> const auto& { return f.robot_radii(); }))
      .def_property_readonly("bucket_radii",
                             view([](const ei::Fleet& f) -> const auto& { return f.bucket_radii(); }));

  m.def(
      "pairs_within",
      [](const py::object& centres, const py::object& radii, double width, double height, double gap) {
        auto c = float_array(centres, "centres", 2);
        auto r = float_array(radii, "radii", 0);
        check_radii(r, c.shape(0), "radii", "centres");
        const MapRect map = map_rect(width, height);
        if (!std::isfinite(gap) || gap < 0.0) bad("gap must be finite and >= 0");
        std::vector<std::array<std::int32_t, 2>> pairs;
        {
          py::gil_scoped_release release;
          pairs = ei::pairs_within(as_centres(c), as_vector(r), map, gap);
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
        auto c = float_array(centres, "centres", 2);
        auto r = float_array(radii, "radii", 0);
        check_radii(r, c.shape(0), "radii", "centres");
        const MapRect map = map_rect(width, height);
        const Vec2 p = point_arg({x, y}, "x, y");
        if (!std::isfinite(radius) || radius < 0.0) bad("radius must be finite and >= 0");
        if (!std::isfinite(gap) || gap < 0.0) bad("gap must be finite and >= 0");
        const auto cm = as_centres(c);
        const auto rm = as_vector(r);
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
        auto rc = float_array(robot_centres, "robot_centres", 2);
        auto rr = float_array(robot_radii, "robot_radii", 0);
        auto bc = float_array(bucket_centres, "bucket_centres", 2);
        auto br = float_array(bucket_radii, "bucket_radii", 0);
        check_radii(rr, rc.shape(0), "robot_radii", "robot_centres");
        check_radii(br, bc.shape(0), "bucket_radii", "bucket_centres");
        const MapRect map = map_rect(width, height);
        if (robot < 0 || robot >= rc.shape(0)) bad("robot must index a row of robot_centres");
        if (carried_bucket < -1 || carried_bucket >= bc.shape(0)) bad("carried_bucket must be -1 or a bucket index");
        finite_arg(heading, "heading");
        if (!std::isfinite(half_angle) || half_angle < 0.0) bad("half_angle must be finite and >= 0");
        if (!std::isfinite(lookahead) || lookahead < 0.0) bad("lookahead must be finite and >= 0");
        const ei::Scene scene{as_centres(rc), as_vector(rr), as_centres(bc), as_vector(br), map};
        const ei::ConeRule rule{half_angle, lookahead, walls};
        return obstacle_tuple(
            ei::nearest_in_cone(scene, robot, heading, carried_bucket, rule, ei::InteractionMask{robots, buckets}));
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
        auto c = float_array(centres, "neighbour_centres", 2);
        auto r = float_array(radii, "neighbour_radii", 0);
        check_radii(r, c.shape(0), "neighbour_radii", "neighbour_centres");
        const MapRect map = map_rect(width, height);
        if (!std::isfinite(radius) || radius <= 0.0) bad("radius must be finite and > 0");
        return ei::best_evade_heading(point_arg({x, y}, "x, y"), finite_arg(heading, "heading"), as_centres(c),
                                      as_vector(r), map, ei::BestEvadeOptions{radius, quirk});
      },
      py::arg("x"), py::arg("y"), py::arg("heading"), py::arg("neighbour_centres"), py::arg("neighbour_radii"),
      py::arg("width"), py::arg("height"), py::arg("radius") = 12.0, py::arg("south_wall_quirk") = true);

  m.def(
      "evaluate_dynamic_window",
      [](std::pair<double, double> position, std::pair<double, double> velocity, double radius,
         std::pair<double, double> goal, const py::object& centres, const py::object& velocities,
         const py::object& radii, double width, double height, double max_speed, double max_accel, double window,
         double horizon, int headings, int speeds, double weight_goal, double weight_clearance, double weight_speed,
         double clearance_cap) {
        auto c = float_array(centres, "obstacle_centres", 2);
        auto v = float_array(velocities, "obstacle_velocities", 2);
        auto r = float_array(radii, "obstacle_radii", 0);
        check_radii(r, c.shape(0), "obstacle_radii", "obstacle_centres");
        if (v.shape(0) != c.shape(0)) bad("obstacle_velocities must have one row per obstacle centre");
        const MapRect map = map_rect(width, height);
        if (!(radius >= 0.0) || !std::isfinite(radius)) bad("radius must be finite and >= 0");
        if (!(max_speed > 0.0) || !std::isfinite(max_speed)) bad("max_speed must be finite and > 0");
        if (!(max_accel > 0.0) || !std::isfinite(max_accel)) bad("max_accel must be finite and > 0");
        if (!(window > 0.0) || !std::isfinite(window)) bad("window must be finite and > 0");
        if (!(horizon > 0.0) || !std::isfinite(horizon)) bad("horizon must be finite and > 0");
        if (headings < 1) bad("headings must be >= 1");
        if (speeds < 1) bad("speeds must be >= 1");
        if (!(clearance_cap > 0.0) || !std::isfinite(clearance_cap)) bad("clearance_cap must be finite and > 0");
        const ei::DynamicWindowParams params{max_speed,   max_accel,   window,           horizon,
                                             headings,    speeds,      finite_arg(weight_goal, "weight_goal"),
                                             finite_arg(weight_clearance, "weight_clearance"),
                                             finite_arg(weight_speed, "weight_speed"), clearance_cap};
        const auto result = ei::evaluate_dynamic_window(point_arg(position, "position"), point_arg(velocity, "velocity"),
                                                        radius, point_arg(goal, "goal"), as_centres(c), as_centres(v),
                                                        as_vector(r), map, params);
        return py::make_tuple(result.found, result.heading, result.speed, result.score);
      },
      py::arg("position"), py::arg("velocity"), py::arg("radius"), py::arg("goal"), py::arg("obstacle_centres"),
      py::arg("obstacle_velocities"), py::arg("obstacle_radii"), py::arg("width"), py::arg("height"),
      py::arg("max_speed") = 50.0, py::arg("max_accel") = 100.0, py::arg("window") = 0.25, py::arg("horizon") = 1.0,
      py::arg("headings") = 32, py::arg("speeds") = 5, py::arg("weight_goal") = 1.0, py::arg("weight_clearance") = 1.0,
      py::arg("weight_speed") = 0.5, py::arg("clearance_cap") = 24.0);
}
