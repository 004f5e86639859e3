// Route following with the greedy world's driver rules (docs/greedy-world.md sections 3, 5 and 6): a robot
// routed over a small hand-built graph stops at every waypoint and raises kArrived only at its destination,
// the graph's robot counts follow it, a loaded robot keeps off storage, a commitment runs only the evade
// test, the stuck rule counts only with something in sight, and leaving evade re-snaps the current
// waypoint. Each expectation is worked out from the rules, not from a run.
#include "fleet.hpp"
#include "fleet_scene.hpp"
#include "waypoint_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace ei {
namespace {

using test::bit;
using test::kDt;
using test::kInf;
using test::make_fleet;
using test::pos;

struct Edge {
  int from, to;
};

/// A graph over `points` whose edges weigh their lengths (the layout's rule).
struct Graph {
  Centres positions;
  WaypointGraph graph;
};

Graph make_graph(const std::vector<Vec2>& points, const std::vector<Edge>& edges,
                 const std::vector<int>& storage = {}) {
  std::vector<test::WeightedEdge> weighted;
  for (const Edge& e : edges) {
    weighted.push_back({e.from, e.to,
                        (points[static_cast<std::size_t>(e.to)] - points[static_cast<std::size_t>(e.from)]).norm()});
  }
  const test::GraphSpec s = test::compressed_rows(test::to_centres(points), weighted, storage);
  return Graph{s.positions, WaypointGraph(s.positions, s.offsets, s.targets, s.weights, s.storage)};
}

/// The greedy world's motion: the driver's rules, conflict distance and gap radius 2.3 r, wait and exit
/// probabilities 0.9 and 0.75 (at the reference step, so not rescaled).
FleetParams driver_params() {
  FleetParams p;
  p.move_rules = MoveRules::driver();
  p.best_evade.walls_alone_make_gap = true;
  p.cone.lookahead = 2.3 * test::kRadius;
  p.best_evade.radius = 2.3 * test::kRadius;
  p.evade_wait_probability = 0.9;
  p.evade_exit_probability = 0.75;
  return p;
}

double speed(const Fleet& f, int i) { return f.velocities().row(i).norm(); }

/// One robot's route, step by step: the waypoints it took up in order, where and how fast it was when it
/// left each one for the next, and its kArrived events.
struct Trace {
  std::vector<int> waypoints;
  std::vector<Vec2> left_at;
  std::vector<double> left_speed;
  int arrivals = 0;
  double arrived_at = -1.0;
};

Trace follow(Fleet& f, int robot, double until) {
  Trace t;
  t.waypoints.push_back(f.current_waypoints()[robot]);
  while (f.time() < until) {
    const int before = f.current_waypoints()[robot];
    const auto event = f.advance(f.time() + kDt);
    const int now = f.current_waypoints()[robot];
    if (now != before) {
      t.waypoints.push_back(now);
      t.left_at.push_back(pos(f, robot));
      t.left_speed.push_back(speed(f, robot));
    }
    if (event && event->kind == EventKind::kArrived && event->robot == robot) {
      ++t.arrivals;
      t.arrived_at = event->time;
      break;
    }
  }
  return t;
}

// Waypoints A (50, 150), B (100, 150), C (100, 200), joined A -> B -> C, and back C -> A.
std::vector<Vec2> abc() { return {{50.0, 150.0}, {100.0, 150.0}, {100.0, 200.0}}; }
constexpr int kA = 0, kB = 1, kC = 2;

TEST(WaypointRoute, ALoneRobotStopsAtEveryWaypointAndArrivesOnlyAtTheEnd) {
  Graph g = make_graph(abc(), {{kA, kB}, {kB, kC}, {kC, kA}});
  Fleet f = make_fleet(driver_params(), {{52.0, 151.0}});
  f.set_waypoint_graph(&g.graph, g.positions);
  EXPECT_EQ(f.current_waypoints()[0], -1);
  f.route_to(0, kC);
  EXPECT_EQ(f.task_kinds()[0], static_cast<std::int8_t>(TaskKind::kRouteTo));
  EXPECT_EQ(f.route_destinations()[0], kC);
  // Snapped to A (nearest), A is not C: drive to A, stop, then B, stop, then C, where the route ends.
  const Trace t = follow(f, 0, 30.0);
  ASSERT_EQ(t.waypoints, (std::vector<int>{-1, kA, kB, kC}));
  // The robot left A for B and B for C standing within tolerance of each.
  const double tolerance = f.params().arrival_tolerance;
  ASSERT_EQ(t.left_at.size(), 3u);
  EXPECT_LT((t.left_at[1] - abc()[kA]).norm(), tolerance);
  EXPECT_EQ(t.left_speed[1], 0.0);
  EXPECT_LT((t.left_at[2] - abc()[kB]).norm(), tolerance);
  EXPECT_EQ(t.left_speed[2], 0.0);
  EXPECT_EQ(t.arrivals, 1);
  EXPECT_LT((pos(f, 0) - abc()[kC]).norm(), tolerance);
  EXPECT_EQ(speed(f, 0), 0.0);
  EXPECT_EQ(f.task_kinds()[0], static_cast<std::int8_t>(TaskKind::kIdle));
  EXPECT_EQ(f.route_destinations()[0], -1);
  // It stays C's robot after arriving.
  EXPECT_EQ(f.current_waypoints()[0], kC);
  EXPECT_EQ(g.graph.robot_counts(), (std::vector<std::int32_t>{0, 0, 1}));
  // A route to where it stands ends at its first evaluation.
  f.route_to(0, kC);
  const Trace again = follow(f, 0, f.time() + 1.0);
  EXPECT_EQ(again.arrivals, 1);
  EXPECT_NEAR(again.arrived_at, f.time(), 1e-12);
}

TEST(WaypointRoute, CountsFollowTheRobotAndAMoveToAPointLeavesTheGraph) {
  Graph g = make_graph(abc(), {{kA, kB}, {kB, kC}, {kC, kA}});
  FleetParams params = driver_params();
  Fleet f = make_fleet(params, {{50.0, 150.0}, {180.0, 280.0}});
  f.set_waypoint_graph(&g.graph, g.positions);
  f.route_to(0, kC);
  while (f.current_waypoints()[0] != kC && f.time() < 30.0) {
    f.advance(f.time() + kDt);
    const int current = f.current_waypoints()[0];
    // Exactly the current waypoint counts the robot (robot 1 has none).
    for (int w = 0; w < 3; ++w) EXPECT_EQ(g.graph.robot_counts()[static_cast<std::size_t>(w)], w == current ? 1 : 0);
  }
  ASSERT_EQ(f.current_waypoints()[0], kC);
  f.move_to(0, Vec2(60.0, 60.0));
  EXPECT_EQ(f.current_waypoints()[0], -1);
  EXPECT_EQ(g.graph.robot_counts(), (std::vector<std::int32_t>{0, 0, 0}));
  // Detaching clears the current waypoints from the graph's counts.
  f.route_to(1, kA);
  f.advance(f.time() + kDt);
  EXPECT_EQ(f.current_waypoints()[1], kC);  // nearest to (180, 280)
  EXPECT_THROW(f.set_waypoint_graph(nullptr, Centres(0, 2)), std::invalid_argument);  // robot 1 is routing
  f.idle(1);
  f.set_waypoint_graph(nullptr, Centres(0, 2));
  EXPECT_EQ(f.current_waypoints()[1], -1);
  EXPECT_EQ(g.graph.robot_counts(), (std::vector<std::int32_t>{0, 0, 0}));
  EXPECT_THROW(f.route_to(0, kA), std::invalid_argument);
}

TEST(WaypointRoute, BadArgumentsAreRefused) {
  Graph g = make_graph(abc(), {{kA, kB}, {kB, kC}, {kC, kA}});
  Fleet f = make_fleet(driver_params(), {{50.0, 150.0}});
  EXPECT_THROW(f.route_to(0, kA), std::invalid_argument);  // no graph
  EXPECT_THROW(f.set_waypoint_graph(&g.graph, Centres::Zero(2, 2)), std::invalid_argument);
  f.set_waypoint_graph(&g.graph, g.positions);
  EXPECT_THROW(f.route_to(0, 3), std::invalid_argument);
  EXPECT_THROW(f.route_to(0, -1), std::invalid_argument);
  EXPECT_THROW(f.route_to(1, kA), std::invalid_argument);
}

TEST(WaypointRoute, ALoadedRobotKeepsOffStorageAndAnEmptyOneDrivesThrough) {
  // A (50, 150) to C (150, 150) through the storage spot S (100, 150), 100 long, or through the aisle node
  // U (100, 200), 141 long.
  const std::vector<Vec2> points{{50.0, 150.0}, {100.0, 150.0}, {150.0, 150.0}, {100.0, 200.0}};
  constexpr int kStart = 0, kSpot = 1, kEnd = 2, kAisle = 3;
  const std::vector<Edge> edges{{kStart, kSpot}, {kSpot, kEnd}, {kStart, kAisle}, {kAisle, kEnd}};
  for (const bool loaded : {false, true}) {
    Graph g = make_graph(points, edges, {kSpot});
    Fleet f = make_fleet(driver_params(), {{50.0, 150.0}}, {{50.0, 150.0}});
    f.set_waypoint_graph(&g.graph, g.positions);
    if (loaded) {
      ASSERT_TRUE(f.pickup(0, 0, 1.0));
    }
    f.route_to(0, kEnd);
    const Trace t = follow(f, 0, 30.0);
    EXPECT_EQ(t.arrivals, 1);
    // Standing on A, the robot snaps to it, arrives and routes on in its first evaluation, so A is never seen
    // as its current waypoint between steps; the graph's first answer is the branch.
    EXPECT_EQ(t.waypoints, (std::vector<int>{-1, loaded ? kAisle : kSpot, kEnd})) << "loaded " << loaded;
  }
}

// A robot parked beside the goal, within the look-ahead but never in the cone within the conflict distance,
// keeps something in sight all the way.
double max_frustration_beside_a_parked_robot(const FleetParams& params) {
  FleetParams p = params;
  p.stop_mask = bit(EventKind::kArrived);
  Fleet f = make_fleet(p, {{50.0, 150.0}, {150.0, 160.0}});
  f.hold(1, kInf);
  f.move_to(0, Vec2(150.0, 150.0), /*detect_conflicts=*/false);
  double most = 0.0;
  while (f.time() < 30.0) {
    const auto event = f.advance(f.time() + kDt);
    most = std::max(most, f.frustrations()[0]);
    if (event) {
      EXPECT_EQ(event->kind, EventKind::kArrived);
      return most;
    }
  }
  ADD_FAILURE() << "no arrival";
  return most;
}

TEST(DriverRules, ACommitmentRunsOnlyTheEvadeTest) {
  // The simple world re-evaluates a braking commitment whenever something is in sight, and every evaluation
  // brakes again, halving frustration's distance to 1; the driver brakes once: f = (0 + 1) / 2 exactly.
  EXPECT_GT(max_frustration_beside_a_parked_robot(FleetParams{}), 0.999);
  EXPECT_EQ(max_frustration_beside_a_parked_robot(driver_params()), 0.5);
}

TEST(DriverRules, TheStuckRuleCountsOnlyWithSomethingInSight) {
  // A goal beyond the east wall: the aim leaves the map at every evaluation, so the robot stands. The simple
  // world fires the stuck rule at the fourth evaluation; the driver, with nothing in sight, never.
  for (const bool driver : {false, true}) {
    Fleet f = make_fleet(driver ? driver_params() : FleetParams{}, {{100.0, 100.0}});
    f.move_to(0, Vec2(250.0, 100.0));
    const auto event = f.advance(5.0);
    if (driver) {
      EXPECT_FALSE(event.has_value());
    } else {
      ASSERT_TRUE(event.has_value());
      EXPECT_EQ(event->kind, EventKind::kBlocked);
      EXPECT_NEAR(event->time, 4 * kDt, 1e-12);
    }
  }
  // With a robot 12 behind it (its disc meets the 9.2 look-ahead, out of the cone), the driver counts too.
  Fleet f = make_fleet(driver_params(), {{100.0, 100.0}, {88.0, 100.0}});
  f.hold(1, kInf);
  f.move_to(0, Vec2(250.0, 100.0));
  const auto event = f.advance(5.0);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, EventKind::kBlocked);
  EXPECT_NEAR(event->time, 4 * kDt, 1e-12);
}

TEST(DriverRules, ArrivalComesBeforeTheConflictTest) {
  // A robot at rest on its goal with another right ahead in its cone: the simple world raises the conflict,
  // the driver arrives.
  for (const bool driver : {false, true}) {
    Fleet f = make_fleet(driver ? driver_params() : FleetParams{}, {{100.0, 100.0}, {109.0, 100.0}});
    f.hold(1, kInf);
    f.move_to(0, Vec2(100.2, 100.0));
    const auto event = f.advance(1.0);
    ASSERT_TRUE(event.has_value());
    EXPECT_EQ(event->kind, driver ? EventKind::kArrived : EventKind::kConflict);
  }
}

TEST(DriverRules, LeavingEvadeResnapsTheCurrentWaypoint) {
  // Routing from A (50, 150) to B (150, 150), with C (50, 100) joined to B: an evade started at A heading
  // south drives the robot towards C, so when it leaves the evade its nearest waypoint is C, not B, and the
  // route goes on from C.
  const std::vector<Vec2> points{{50.0, 150.0}, {150.0, 150.0}, {50.0, 100.0}};
  constexpr int kFrom = 0, kTo = 1, kAside = 2;
  Graph g = make_graph(points, {{kFrom, kTo}, {kAside, kTo}});
  FleetParams params = driver_params();
  params.seed = 7;
  Fleet f = make_fleet(params, {{50.0, 150.0}});
  f.set_waypoint_graph(&g.graph, g.positions);
  f.route_to(0, kTo);
  f.advance(f.time() + kDt);  // snap to A, arrive there, route on to B
  ASSERT_EQ(f.current_waypoints()[0], kTo);
  f.set_heading(0, -M_PI / 2);
  f.begin_evade(0, 0.8);  // nothing near: the gap search keeps the heading south
  Vec2 exit_at = Vec2::Constant(std::nan(""));
  while (f.time() < 10.0) {
    f.advance(f.time() + kDt);
    if (f.manoeuvre_kinds()[0] == static_cast<std::int8_t>(ManoeuvreKind::kNone)) {
      exit_at = pos(f, 0);
      break;
    }
  }
  ASSERT_TRUE(exit_at.allFinite());
  // 0.8 s south from rest at a = 100 to v = 50: 12.5 accelerating, 15 cruising; at least 27.5 south of A, so
  // nearer to C than to A.
  ASSERT_LT(exit_at.y(), 125.0);
  EXPECT_EQ(f.current_waypoints()[0], kAside);
  EXPECT_EQ(g.graph.nearest(exit_at.x(), exit_at.y()), kAside);
  EXPECT_EQ(g.graph.robot_counts(), (std::vector<std::int32_t>{0, 0, 1}));
  const Trace t = follow(f, 0, 30.0);
  EXPECT_EQ(t.waypoints, (std::vector<int>{kAside, kTo}));
  EXPECT_EQ(t.arrivals, 1);
  ASSERT_EQ(t.left_at.size(), 1u);
  EXPECT_LT((t.left_at[0] - points[kAside]).norm(), f.params().arrival_tolerance);
}

TEST(DriverRules, AResnappedMoveToAPointEndsAtTheWaypoint) {
  // Section 6: a free move interrupted by an evade gets a waypoint, drives to it, loses it there and is done
  // at the waypoint's position rather than at its own point.
  const std::vector<Vec2> points{{50.0, 100.0}, {150.0, 150.0}};
  Graph g = make_graph(points, {{0, 1}, {1, 0}});
  Fleet f = make_fleet(driver_params(), {{50.0, 150.0}});
  f.set_waypoint_graph(&g.graph, g.positions);
  f.move_to(0, Vec2(50.0, 250.0));
  f.set_heading(0, -M_PI / 2);
  f.begin_evade(0, 0.8);
  while (f.time() < 10.0 && f.manoeuvre_kinds()[0] != static_cast<std::int8_t>(ManoeuvreKind::kNone))
    f.advance(f.time() + kDt);
  ASSERT_EQ(f.current_waypoints()[0], 0);
  const Trace t = follow(f, 0, 30.0);
  EXPECT_EQ(t.arrivals, 1);
  EXPECT_EQ(t.waypoints, (std::vector<int>{0, -1}));
  EXPECT_LT((pos(f, 0) - points[0]).norm(), f.params().arrival_tolerance);
  EXPECT_EQ(g.graph.robot_counts(), (std::vector<std::int32_t>{0, 0}));
}

TEST(DriverRules, EvadeRenewsItsCommitmentAndTheMoveKeepsIt) {
  // An uncommitted evade (the stuck rule's) heading east, goal due north, exit probability 1: its first
  // evaluation (t = dt) drives on east and leaves. Renewed, the commitment lasts to dt + t_c, with t_c =
  // (sqrt(2 a r + v^2) - v) / (2 a) = (sqrt(3300) - 50) / 200 = 0.0372 for a = 100, r = 4, v = 50; the move
  // inside it runs only the evade test, so the robot keeps east at 2 dt = 0.033 and 3 dt = 0.050 and turns
  // to the goal at 4 dt = 0.067. Not renewed, the move acts at once and turns north at dt.
  const double t_c = (std::sqrt(3300.0) - 50.0) / 200.0;
  ASSERT_GT(kDt + t_c, 3 * kDt);
  ASSERT_LT(kDt + t_c, 4 * kDt);
  for (const bool renew : {true, false}) {
    FleetParams p = driver_params();
    p.evade_exit_probability = 1.0;
    p.move_rules.evade_renews_commitment = renew;
    Fleet f = make_fleet(p, {{100.0, 100.0}});
    f.move_to(0, Vec2(100.0, 250.0));
    f.begin_evade(0, 0.0);
    std::vector<double> headings;
    for (int k = 0; k < 4; ++k) {
      f.advance(f.time() + kDt);
      headings.push_back(f.headings()[0]);
    }
    EXPECT_EQ(f.manoeuvre_kinds()[0], static_cast<std::int8_t>(ManoeuvreKind::kNone));
    const double north = M_PI / 2;
    // Turned at 4 dt after creeping a fraction of a unit east: north within 10 milliradians.
    const int turned = renew ? 3 : 0;
    for (int k = 0; k < 4; ++k) {
      if (k < turned) {
        EXPECT_EQ(headings[static_cast<std::size_t>(k)], 0.0) << "step " << k + 1 << ", renew " << renew;
      } else {
        EXPECT_NEAR(headings[static_cast<std::size_t>(k)], north, 1e-2) << "step " << k + 1 << ", renew " << renew;
      }
    }
  }
}

TEST(DriverRules, TheCruiseEstimateShortensTheTriangleByTheTolerance) {
  // Reference steps show a commitment as a step end. A robot at rest facing a goal 5 east acts first at
  // max_step = 0.144 s; accelerating to 50 and braking take 25 > 5, so it commits to the switching time of
  // the triangular profile, sqrt(2) sqrt(2 a d) / (2 a) later, with d = 5 (simple) or 5 - 2.5/3 (driver, at
  // f = 0 the acceleration is a). The next step ends at max_step again (0.288), the one after that exactly
  // at the commitment's end.
  for (const bool driver : {false, true}) {
    const double d = driver ? 5.0 - 2.5 / 3.0 : 5.0;
    const double end = 0.144 + M_SQRT2 * std::sqrt(2.0 * 100.0 * d) / 200.0;
    ASSERT_GT(end, 0.288 + 1.0 / 60.0);
    for (const double margin : {-1e-6, 1e-6}) {
      FleetParams p = driver ? driver_params() : FleetParams{};
      p.reference_steps = true;
      p.float_velocity_quirk = false;
      Fleet f = make_fleet(p, {{100.0, 150.0}});
      f.move_to(0, Vec2(105.0, 150.0));
      EXPECT_FALSE(f.advance(end + margin).has_value());
      // Two max steps, then either the cut at `end - 1e-6`, or the step to `end` and the cut after it.
      EXPECT_EQ(f.steps_taken(), margin < 0.0 ? 3u : 4u) << "driver " << driver << ", margin " << margin;
    }
  }
}

TEST(DriverRules, ANaNCommitmentLeavesAStaleInfiniteHorizonThatCountsTowardsTheStuckRule) {
  // The path behind GoThruAll's stuck evades (docs/greedy-world.md, "Stuck evades with nothing in sight"),
  // staged with reference steps in double precision. A drive manoeuvre brings the robot to (195, 150) at 8
  // units/s heading east, 0.5 short of waypoint W (195.5, 150) on its route to N (198, 150). The move then
  // finds no braking needed (8^2 / 2a = 0.32 < 0.5) and a triangle with the goal shortened to 0.5 - 2.5/3 < 0:
  // sqrt(2 a (-1/3) + 64) is NaN, so no commitment. The next step (0.144 s) would take it past x = 196 into
  // the east wall: rejected, at rest, target 0. After the penalty it arrives at W and routes on to N, still
  // with the NaN commitment: nothing else pending, so the horizon is infinite and the look-ahead 0 * inf,
  // NaN, which sees nothing and lets the stuck rule count. N cannot hold the robot's disc, so it stands there
  // for good with target 0 and nothing pending: the stale horizon stays infinite and the fourth evaluation
  // is BLOCKED. With a fresh horizon (the floor) the lone robot never counts.
  const std::vector<Vec2> points{{195.5, 150.0}, {198.0, 150.0}};
  constexpr int kW = 0, kN = 1;
  for (const bool stale : {true, false}) {
    Graph g = make_graph(points, {{kW, kN}, {kN, kW}});
    FleetParams p = driver_params();
    p.reference_steps = true;
    p.float_velocity_quirk = false;
    p.move_rules.stale_horizon_quirk = stale;
    Fleet f = make_fleet(p, {{191.0, 150.0}});
    f.set_waypoint_graph(&g.graph, g.positions);
    f.route_to(0, kN);
    f.begin_drive(0, 0.0, 8.0, 0.5);
    const auto event = f.advance(10.0);
    const std::vector<Event> log = f.drain_log();
    EXPECT_EQ(test::count_events(log, EventKind::kCollided), 1) << "stale " << stale;
    EXPECT_EQ(f.collisions()(0, 2), 1);  // the wall
    EXPECT_EQ(f.current_waypoints()[0], kN);
    if (stale) {
      ASSERT_TRUE(event.has_value());
      EXPECT_EQ(event->kind, EventKind::kBlocked);
      // Collision at 0.5 + 0.144, penalty to 1.144 (arrival at W), then four evaluations 0.144 apart.
      EXPECT_NEAR(event->time, 0.644 + 0.5 + 4 * 0.144, 1e-9);
    } else {
      EXPECT_FALSE(event.has_value());
    }
  }
}

TEST(DriverRules, WallsAloneMakeAGap) {
  // 5 from the west wall with nothing else near: the simple world keeps the heading, the driver turns away
  // from the wall (the one gap is the full circle from the wall's bearing pi, bisected at 2 pi = 0).
  for (const bool driver : {false, true}) {
    Fleet f = make_fleet(driver ? driver_params() : FleetParams{}, {{5.0, 150.0}});
    f.set_heading(0, M_PI / 2);
    EXPECT_NEAR(f.best_evade_heading_of(0), driver ? 0.0 : M_PI / 2, 1e-12);
    // The free function agrees.
    BestEvadeOptions options;
    options.radius = 9.2;
    options.walls_alone_make_gap = driver;
    const double heading = best_evade_heading(Vec2(5.0, 150.0), M_PI / 2, Centres(0, 2), Radii(0), MapRect{}, options);
    EXPECT_NEAR(heading, driver ? 0.0 : M_PI / 2, 1e-12);
  }
}

}  // namespace
}  // namespace ei
