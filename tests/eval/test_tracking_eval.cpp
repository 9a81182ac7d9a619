// The trackers on the simulator's moving sequences (examples/eval/tracking_eval.hpp), with bounds a
// little looser than the figures docs/pipelines/tracking.md reports, so that a change that makes
// tracking worse fails here. Every frame of every built-in sequence is rendered (about a minute on
// two cores), so this is one test: ctest runs each test in a process of its own, and five tests
// would render everything five times.
#include <gtest/gtest.h>

#include <map>

#include "eval/tracking_eval.hpp"

namespace {

using parvis_examples::SequenceResult;

const std::map<std::string, SequenceResult>& results() {
  static const std::map<std::string, SequenceResult> all = [] {
    std::map<std::string, SequenceResult> out;
    const parvis::Executor ex = parvis::Executor::cpu(2);
    for (const auto& sequence : parvis::sim::tracking_sequences()) {
      parvis::BallTrackerConfig config;
      config.physics = parvis_examples::physics_of(sequence);
      const auto frames = parvis_examples::detect_sequence(ex, sequence, 1);
      out[sequence.name] = parvis_examples::score_sequence(sequence, frames, {}, config);
    }
    return out;
  }();
  return all;
}

const SequenceResult& result(const std::string& name) {
  const auto it = results().find(name);
  EXPECT_NE(it, results().end()) << name;
  static const SequenceResult none;
  return it == results().end() ? none : it->second;
}

void tracker_beats_raw_detections_and_the_seed003_filter() {
  for (const char* name : {"rolling", "lob", "pass_behind_robot", "observer_moving"}) {
    const SequenceResult& r = result(name);
    EXPECT_GT(r.scored_frames, 35) << name;
    EXPECT_LT(r.tracker_position_rmse_m, r.raw_position_rmse_m) << name;
    EXPECT_LT(r.tracker_ground_rmse_m, r.reference_position_rmse_m) << name;
    // Not on the pass behind the robot: the detections of the half-hidden ball going in and coming
    // out are biased along its path, and the seed-003 filter's heavy smoothing ignores them where
    // this tracker follows them (docs/pipelines/tracking.md, what is weak).
    if (std::string(name) != "pass_behind_robot") {
      EXPECT_LT(r.tracker_velocity_rmse_mps, r.reference_velocity_rmse_mps) << name;
    }
    EXPECT_EQ(r.ball_track_ids, 1) << name << ": the ball's track was lost and started again";
    EXPECT_LE(r.frames_to_confirm, 3) << name;
  }
  EXPECT_LT(result("rolling").tracker_position_rmse_m, 0.8 * result("rolling").raw_position_rmse_m);
  EXPECT_LT(result("rolling").tracker_velocity_rmse_mps, 0.1);
  EXPECT_LT(result("observer_moving").tracker_velocity_rmse_mps, 0.1);
  EXPECT_LT(result("pass_behind_robot").tracker_velocity_rmse_mps, 0.25);
}

void the_lobs_landing_is_predicted_within_30cm() {
  const SequenceResult& r = result("lob");
  EXPECT_TRUE(r.landing_error_m.has_value()) << "no landing predicted 0.3 s before it";
  if (!r.landing_error_m) return;
  EXPECT_LT(*r.landing_error_m, 0.3);
  EXPECT_LT(std::abs(*r.landing_time_error_s), 0.05);
}

void a_hidden_ball_keeps_its_track() {
  const SequenceResult& r = result("pass_behind_robot");
  EXPECT_GT(r.hidden_s, 0.8);
  EXPECT_EQ(r.ball_track_ids, 1);
  EXPECT_LT(r.coasting_rmse_m, 0.3);
}

void one_frame_false_balls_make_no_confirmed_track() {
  int injected = 0;
  for (const auto& [name, r] : results()) {
    injected += r.injected_false_positives;
    EXPECT_EQ(r.false_confirmed_tracks, 0) << name;
    EXPECT_EQ(r.detector_false_confirmed_tracks, 0) << name;
  }
  EXPECT_GT(injected, 100);
}

void crossing_robots_keep_their_ids() {
  const SequenceResult& r = result("robots_crossing");
  EXPECT_EQ(r.obstacles, 2);
  EXPECT_EQ(r.obstacle_id_switches, 0);
  EXPECT_LT(r.obstacle_tracker_rmse_m, 0.15);
  for (const char* name : {"pass_behind_robot", "observer_moving", "person_walking"})
    EXPECT_EQ(result(name).obstacle_id_switches, 0) << name;
}

TEST(TrackingEval, EverySequenceMeetsItsBounds) {
  {
    SCOPED_TRACE("ball accuracy");
    tracker_beats_raw_detections_and_the_seed003_filter();
  }
  {
    SCOPED_TRACE("lob landing");
    the_lobs_landing_is_predicted_within_30cm();
  }
  {
    SCOPED_TRACE("hidden ball");
    a_hidden_ball_keeps_its_track();
  }
  {
    SCOPED_TRACE("false balls");
    one_frame_false_balls_make_no_confirmed_track();
  }
  {
    SCOPED_TRACE("obstacles");
    crossing_robots_keep_their_ids();
  }
}

}  // namespace
