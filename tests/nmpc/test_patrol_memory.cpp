// A patrol's turning points are learnt from measurements at horizon starts,
// and the prediction then follows it back and forth.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "coopmmr/nmpc/patrol_memory.hpp"
#include "coopmmr/scenario/scenario.hpp"
#include "coopmmr/sim/closed_loop.hpp"

namespace coopmmr::nmpc {
namespace {

// A disc walking a = (2, 0.5) .. b = (2.5, 4.5) and back at 0.2 m/s (legs of
// 20.16 s), 3 s into its first leg at t = 0: the scenario's own piecewise
// linear motion, measured as the closed loop measures it.
struct Patrol {
  Vec2 a{2.0, 0.5}, b{2.5, 4.5};
  double speed = 0.2, phase = 3.0;
  scenario::Scenario s;
  Patrol() {
    const double leg = (b - a).norm() / speed;
    scenario::DynamicObstacle o{"patrol", 0.2, {{0.0, a + (b - a) * (phase / leg)}}};
    bool forward = true;
    for (double t = leg - phase; t < 300; t += leg, forward = !forward) o.waypoints.push_back({t, forward ? b : a});
    s.dynamic_obstacles = {o};
  }
  Vec2 Position(double t) const { return s.dynamic_obstacles[0].PositionAt(t); }
  Vec2 Velocity(double t) const { return s.dynamic_obstacles[0].VelocityAt(t); }
  PredictedObstacle Measured(double t) const { return sim::MeasuredObstacles(s, t)[0]; }
};

const Patrol kPatrol;

TEST(PatrolMemory, AConstantVelocityPredictionUntilTheMoverIsSeenToTurn) {
  PatrolMemory memory;
  for (double t = 0; t <= 15; t += 3) memory.Observe({kPatrol.Measured(t)});
  EXPECT_TRUE(memory.TurningPoints(0).empty());
  const PredictedObstacle o = memory.Foresee({kPatrol.Measured(15)})[0];
  EXPECT_FALSE(std::isfinite(o.turn_in));
  EXPECT_LT((o.At(10) - (o.position + o.velocity * 10)).norm(), 1e-12);
}

TEST(PatrolMemory, ATurnBetweenTwoMeasurementsIsPlacedWhereTheSpeedCoversBothLegs) {
  PatrolMemory memory;
  for (double t = 0; t <= 21; t += 3) memory.Observe({kPatrol.Measured(t)});  // turns at b at t = 17.16 s
  ASSERT_EQ(memory.TurningPoints(0).size(), 1u);
  EXPECT_LT((memory.TurningPoints(0)[0] - kPatrol.b).norm(), 1e-9);
}

TEST(PatrolMemory, BothEndsSeenPredictTheWholePatrol) {
  PatrolMemory memory;
  double t = 0;
  for (; t <= 60; t += 3) memory.Observe({kPatrol.Measured(t)});
  ASSERT_EQ(memory.TurningPoints(0).size(), 2u);
  const PredictedObstacle o = memory.Foresee({kPatrol.Measured(t)})[0];
  ASSERT_TRUE(std::isfinite(o.turn_in) && std::isfinite(o.leg));
  for (double tau = 0; tau <= 90; tau += 0.25) {
    EXPECT_LT((o.At(tau) - kPatrol.Position(t + tau)).norm(), 1e-9) << tau;
    EXPECT_LT((o.VelocityAt(tau) - kPatrol.Velocity(t + tau)).norm(), 1e-9) << tau;
  }
  // Predicted on from a later time, it is the same motion.
  for (double first : {1.0, 7.5, 30.0})
    for (double tau : {0.0, 2.0, 13.0, 41.0}) EXPECT_LT((o.After(first).At(tau) - o.At(first + tau)).norm(), 1e-9);
}

TEST(PatrolMemory, OnItsWayCoversEveryPredictedPositionUpToThen) {
  PredictedObstacle o{Vec2(0, 0), Vec2(0, 0.3), 0.2};
  o.turn_in = 2.0;
  o.leg = 3.0;
  for (double t : {1.0, 4.0, 9.0}) {
    const auto discs = o.OnItsWay(t, 0.1);
    for (double tau = 0; tau <= t; tau += 0.01) {
      bool covered = false;
      for (const ObstacleDisc& d : discs) covered |= (o.At(tau) - d.centre).norm() <= d.radius - 0.2;
      EXPECT_TRUE(covered) << t << " " << tau;
    }
  }
}

TEST(PatrolMemory, AMoverThatParksOrComesBackOnAnotherLineTurnsNothing) {
  const PredictedObstacle going{Vec2(0, 0), Vec2(0.2, 0), 0.2};
  PredictedObstacle parked{Vec2(0.6, 0), Vec2(0, 0), 0.2}, back{Vec2(0.6, 0), Vec2(-0.2, 0), 0.2};
  parked.time = 3;
  back.time = 6;
  PatrolMemory stops;
  for (const PredictedObstacle& o : {going, parked, back}) stops.Observe({o});
  EXPECT_TRUE(stops.TurningPoints(0).empty());
  PredictedObstacle elsewhere{Vec2(0.3, 1.0), Vec2(-0.2, 0), 0.2};  // back, 1 m off its line
  elsewhere.time = 3;
  PatrolMemory moves;
  moves.Observe({going});
  moves.Observe({elsewhere});
  EXPECT_TRUE(moves.TurningPoints(0).empty());
  PredictedObstacle turned = elsewhere;  // the same, on its line: it turned at x = 0.45
  turned.position.y() = 0;
  PatrolMemory turns;
  turns.Observe({going});
  turns.Observe({turned});
  ASSERT_EQ(turns.TurningPoints(0).size(), 1u);
  EXPECT_NEAR(turns.TurningPoints(0)[0].x(), 0.45, 1e-12);
}

TEST(PatrolMemory, OptionsAreChecked) {
  std::string error;
  EXPECT_TRUE(PatrolMemory::Options{}.IsValid(&error));
  EXPECT_FALSE(PatrolMemory::Options{.line_tolerance = 0}.IsValid(&error));
  EXPECT_EQ(error, "line_tolerance must be > 0");
  EXPECT_THROW(PatrolMemory(PatrolMemory::Options{.longest_gap = 0}), std::invalid_argument);
}

}  // namespace
}  // namespace coopmmr::nmpc
