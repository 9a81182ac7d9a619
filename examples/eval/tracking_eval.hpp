#pragma once
// The trackers on the simulator's moving sequences (docs/pipelines/tracking.md): every frame is
// rendered, run through Perception, and its detections fed to BallTracker, ObstacleTracker and the
// seed-003 ReferenceBallFilter; the results are compared with the sequences' closed-form truth.
// Used by examples/tracking_eval.cpp (parvis_tracking_eval) and tests/eval/test_tracking_eval.cpp.
//
// Two passes over the same detections: a clean one for the errors, and one with one-frame false
// balls injected at random (positions in the camera's view, on the ground or in the air) for the
// count of false confirmed tracks.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "eval/scene_lut.hpp"
#include "parvis/ball_tracker.hpp"
#include "parvis/obstacle_tracker.hpp"
#include "parvis/opencv.hpp"
#include "parvis/perception.hpp"
#include "parvis/reference_ball_filter.hpp"
#include "parvis/sim/renderer.hpp"
#include "parvis/sim/sequence.hpp"

namespace parvis_examples {

struct TrackingEvalOptions {
  std::uint64_t seed = 1;
  double false_positive_rate = 0.3;  // false balls injected per frame in the second pass (Poisson mean)
  double match_radius_mm = 500;      // a detection or track within this of the truth is of that object
  int settle_frames = 10;            // errors count from this many frames after the track's confirmation
};

// What one sequence's frames hold once rendered and detected (the expensive part, done once).
struct DetectedFrame {
  double time_s = 0;
  parvis::GroundPose robot;  // the observer's field pose
  std::vector<parvis::BallMeasurement> balls;
  std::vector<parvis::ObstacleMeasurement> obstacles;
  bool ball_exists = false;                                     // the sequence has a ball
  bool ball_visible = false;                                    // its depth pixels > 0 (not hidden behind something)
  Eigen::Vector3d ball_truth{0, 0, 0}, ball_velocity{0, 0, 0};  // field frame
  bool ball_in_air = false;
  std::vector<Eigen::Vector2d> obstacle_truth;  // robots and people, field frame, scene order
};

struct SequenceResult {
  std::string name;
  int frames = 0;
  // Ball, over the frames with a raw detection of the ball from settle_frames after confirmation:
  int scored_frames = 0;
  double raw_position_rmse_m = std::numeric_limits<double>::quiet_NaN();
  double reference_position_rmse_m = std::numeric_limits<double>::quiet_NaN();  // ground (x, y) only
  double tracker_position_rmse_m = std::numeric_limits<double>::quiet_NaN();
  double tracker_ground_rmse_m = std::numeric_limits<double>::quiet_NaN();  // (x, y), to compare with the reference
  double tracker_velocity_rmse_mps = std::numeric_limits<double>::quiet_NaN();
  double reference_velocity_rmse_mps = std::numeric_limits<double>::quiet_NaN();
  int frames_to_confirm = -1;  // from the first frame the ball is detected to its confirmed track
  int ball_track_ids = 0;      // distinct confirmed ids that followed the ball (1 = never lost)
  double hidden_s = 0;         // time the ball was hidden
  double coasting_rmse_m = std::numeric_limits<double>::quiet_NaN();  // tracker error while hidden
  std::optional<double> landing_error_m;  // lob: the landing point predicted 0.3 s before it lands
  std::optional<double> landing_time_error_s;
  // Obstacles: each true obstacle's nearest confirmed track within match_radius, frame by frame.
  int obstacles = 0;
  double obstacle_raw_rmse_m = std::numeric_limits<double>::quiet_NaN();
  double obstacle_tracker_rmse_m = std::numeric_limits<double>::quiet_NaN();
  int obstacle_id_switches = 0;
  // Confirmed ball tracks that were never near the true ball: in the clean pass (the detector's own
  // false balls) and in the pass with injected one-frame false balls (those and the injected ones).
  int detector_false_confirmed_tracks = 0;
  int injected_false_positives = 0;
  int false_confirmed_tracks = 0;
};

namespace tracking_detail {

inline double rms(const std::vector<double>& squares) {
  if (squares.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (double s : squares) sum += s;
  return std::sqrt(sum / static_cast<double>(squares.size()));
}

inline parvis::GroundPose ground_pose(const parvis::sim::Observer& o) {
  return {static_cast<double>(o.x), static_cast<double>(o.y), static_cast<double>(o.heading)};
}

// Confirmed track ids that never came near the true ball.
inline int tracks_never_near(std::vector<int> confirmed, const std::vector<int>& near_ball) {
  std::sort(confirmed.begin(), confirmed.end());
  confirmed.erase(std::unique(confirmed.begin(), confirmed.end()), confirmed.end());
  int count = 0;
  for (int id : confirmed)
    if (std::find(near_ball.begin(), near_ball.end(), id) == near_ball.end()) ++count;
  return count;
}

}  // namespace tracking_detail

// The field's ball physics as a team would calibrate them (rolling friction of its carpet, the
// ball's bounce): the sequence's own ball motion. Without a ball motion, the defaults.
inline parvis::BallPhysics physics_of(const parvis::sim::Sequence& sequence) {
  parvis::BallPhysics physics;
  for (std::size_t i = 0; i < sequence.scene.objects.size(); ++i) {
    if (sequence.scene.objects[i].type != parvis::sim::ObjectClass::ball) continue;
    physics.radius_mm = sequence.scene.objects[i].size.x() / 2.0;
    const parvis::sim::Motion* m = sequence.motion_of(i);
    if (m == nullptr) break;
    physics.rolling_deceleration_mmps2 = m->deceleration;
    if (m->kind == parvis::sim::Motion::Kind::ballistic) {
      physics.gravity_mmps2 = m->gravity;
      physics.restitution = m->restitution;
      physics.bounce_friction = m->bounce_friction;
      physics.min_bounce_speed_mmps = m->min_bounce_speed;
    }
    break;
  }
  return physics;
}

// Renders and detects every frame of a sequence.
inline std::vector<DetectedFrame> detect_sequence(const parvis::Executor& ex, const parvis::sim::Sequence& sequence,
                                                  std::uint64_t seed) {
  using namespace parvis;
  sim::RenderOptions render_options;
  render_options.seed = seed;
  const sim::Renderer renderer(sim::Rig::generic(), sim::NoiseModel{}, render_options);
  sim::Frame frame;
  renderer.render(sequence.scene_at(0), 0, frame);
  Perception perception(ex, sim::camera_model(renderer.rig()), scene_lut(), frame.robot_from_depth);
  const Eigen::Vector3d camera_robot = frame.robot_from_depth.translation().cast<double>();
  std::optional<std::size_t> ball;
  std::vector<std::size_t> obstacles;
  for (std::size_t i = 0; i < sequence.scene.objects.size(); ++i) {
    const sim::ObjectClass type = sequence.scene.objects[i].type;
    if (type == sim::ObjectClass::ball && !ball) ball = i;
    if (type == sim::ObjectClass::robot || type == sim::ObjectClass::person) obstacles.push_back(i);
  }
  std::vector<DetectedFrame> out;
  for (int f = 0; f < sequence.frame_count(); ++f) {
    const double t = sequence.time_of(f);
    const sim::Scene scene = sequence.scene_at(t);
    renderer.render(scene, static_cast<std::uint64_t>(f), frame);
    perception.set_field_pose(frame.field_from_robot);
    const sim::Frame& rendered = frame;
    const Detections& d = perception.process(host_view(rendered.depth), host_view(rendered.colour));
    DetectedFrame df;
    df.time_s = t;
    df.robot = tracking_detail::ground_pose(scene.observer);
    for (const BallDetection& b : d.balls) df.balls.push_back(ball_measurement(b, camera_robot));
    for (const ObstacleDetection& o : d.obstacles) df.obstacles.push_back(obstacle_measurement(o));
    if (ball) {
      const sim::ObjectState s = sequence.state_at(*ball, t);
      df.ball_exists = true;
      df.ball_visible = frame.objects[*ball].depth_pixels > 0;
      df.ball_truth = s.position.cast<double>();
      df.ball_velocity = s.velocity.cast<double>();
      df.ball_in_air = s.in_air;
    }
    for (std::size_t i : obstacles)
      df.obstacle_truth.push_back(sequence.state_at(i, t).position.head<2>().cast<double>());
    out.push_back(std::move(df));
  }
  return out;
}

// One-frame false balls: Poisson(rate) per frame, 1-6 m ahead within the view's width, on the
// ground or up to 1.5 m high, each with the covariance a real detection there would have.
inline std::vector<std::vector<parvis::BallMeasurement>> false_balls(std::size_t frames, double rate,
                                                                     std::uint64_t seed) {
  std::mt19937_64 rng(seed * 7919 + 17);
  std::poisson_distribution<int> count(rate);
  std::uniform_real_distribution<double> ahead(1000, 6000), side(-0.6, 0.6), up(0, 1), chance(0, 1);
  std::vector<std::vector<parvis::BallMeasurement>> out(frames);
  for (auto& f : out)
    for (int k = count(rng); k > 0; --k) {
      parvis::BallMeasurement m;
      const double x = ahead(rng);
      m.position_mm = {x, side(rng) * x, chance(rng) < 0.5 ? 110.0 : 110 + 1400 * up(rng)};
      m.covariance = parvis::rgbd_ball_covariance(m.position_mm, {0, 0, 700});
      f.push_back(m);
    }
  return out;
}

inline SequenceResult score_sequence(const parvis::sim::Sequence& sequence, const std::vector<DetectedFrame>& frames,
                                     const TrackingEvalOptions& options,
                                     const parvis::BallTrackerConfig& ball_config = {},
                                     const parvis::ObstacleTrackerConfig& obstacle_config = {}) {
  using tracking_detail::rms;
  SequenceResult r;
  r.name = sequence.name;
  r.frames = static_cast<int>(frames.size());
  const double r2 = options.match_radius_mm * options.match_radius_mm;
  const double frame_s = 1.0 / sequence.rate_hz;

  // The lob's first touchdown, and the frame 0.3 s before it.
  std::optional<parvis::sim::GroundContact> touchdown;
  for (std::size_t i = 0; i < sequence.scene.objects.size(); ++i)
    if (sequence.scene.objects[i].type == parvis::sim::ObjectClass::ball) {
      const auto contacts = sequence.ground_contacts(i);
      if (!contacts.empty()) touchdown = contacts.front();
      break;
    }

  parvis::BallTracker balls(ball_config);
  parvis::ReferenceBallFilter reference;
  std::vector<int> clean_near_ball, clean_confirmed;
  std::vector<double> raw, tracked, ground, velocity, ref, ref_velocity, coasting;
  std::vector<double> obstacle_raw, obstacle_tracked;
  std::vector<int> ball_ids, obstacle_ids(frames.empty() ? 0 : frames.front().obstacle_truth.size(), 0);
  int first_detected = -1, confirmed_at = -1;
  bool landing_scored = false;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const DetectedFrame& df = frames[f];
    balls.update(df.time_s, df.robot, df.balls);
    for (std::size_t i = 0; i < balls.track_count(); ++i) {
      const auto& t = balls.track(i);
      if (df.ball_exists && (t.position_mm - df.ball_truth).squaredNorm() < 4 * r2) clean_near_ball.push_back(t.id);
      if (t.confirmed) clean_confirmed.push_back(t.id);
    }
    // The reference takes the detection nearest to its own estimate (the first one to start).
    const parvis::BallMeasurement* pick = nullptr;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& m : df.balls) {
      const double d =
          reference.started()
              ? (df.robot.to_ground(m.position_mm).head<2>() - reference.predict_mm(df.time_s)).squaredNorm()
              : 0;
      if (d < best) best = d, pick = &m;
    }
    reference.update(df.time_s, df.robot, pick);
    if (!df.ball_exists) continue;

    // The raw detection of the ball: the nearest within the match radius.
    std::optional<Eigen::Vector3d> raw_hit;
    for (const auto& m : df.balls) {
      const Eigen::Vector3d g = df.robot.to_ground(m.position_mm);
      if ((g - df.ball_truth).squaredNorm() < r2 &&
          (!raw_hit || (g - df.ball_truth).squaredNorm() < (*raw_hit - df.ball_truth).squaredNorm()))
        raw_hit = g;
    }
    if (raw_hit && first_detected < 0) first_detected = static_cast<int>(f);
    const parvis::BallTrack* track = balls.ball();
    const bool on_ball = track && (track->position_mm - df.ball_truth).squaredNorm() < 4 * r2;
    if (on_ball && confirmed_at < 0) confirmed_at = static_cast<int>(f);
    if (on_ball && std::find(ball_ids.begin(), ball_ids.end(), track->id) == ball_ids.end())
      ball_ids.push_back(track->id);
    if (!df.ball_visible) {
      r.hidden_s += frame_s;
      if (track) coasting.push_back((track->position_mm - df.ball_truth).squaredNorm() / 1e6);
    }
    if (touchdown && !landing_scored && df.time_s + frame_s > touchdown->time - 0.3) {
      landing_scored = true;
      const auto landing = balls.landing();
      if (landing) {
        r.landing_error_m =
            (landing->position_mm.head<2>() - touchdown->position.head<2>().cast<double>()).norm() / 1000;
        r.landing_time_error_s = landing->time_s - touchdown->time;
      }
    }
    if (!raw_hit || confirmed_at < 0 || static_cast<int>(f) < confirmed_at + options.settle_frames || !track) continue;
    ++r.scored_frames;
    raw.push_back((*raw_hit - df.ball_truth).squaredNorm() / 1e6);
    tracked.push_back((track->position_mm - df.ball_truth).squaredNorm() / 1e6);
    ground.push_back((track->position_mm - df.ball_truth).head<2>().squaredNorm() / 1e6);
    velocity.push_back((track->velocity_mmps - df.ball_velocity).squaredNorm() / 1e6);
    ref.push_back((reference.position_mm() - df.ball_truth.head<2>()).squaredNorm() / 1e6);
    ref_velocity.push_back((reference.velocity_mmps() - df.ball_velocity.head<2>()).squaredNorm() / 1e6);
  }
  // Obstacles: each true obstacle's nearest confirmed track, frame by frame.
  parvis::ObstacleTracker obstacle_tracker(obstacle_config);
  for (const DetectedFrame& df : frames) {
    obstacle_tracker.update(df.time_s, df.robot, df.obstacles);
    for (std::size_t k = 0; k < df.obstacle_truth.size(); ++k) {
      const Eigen::Vector2d& truth = df.obstacle_truth[k];
      double best_raw = std::numeric_limits<double>::infinity();
      const Eigen::Matrix2d rot = df.robot.rotation().topLeftCorner<2, 2>();
      for (const auto& m : df.obstacles)
        best_raw = std::min(
            best_raw, (rot * m.position_mm + Eigen::Vector2d(df.robot.x_mm, df.robot.y_mm) - truth).squaredNorm());
      if (best_raw < r2) obstacle_raw.push_back(best_raw / 1e6);
      const parvis::ObstacleTrack* nearest = nullptr;
      double best_track = r2;
      for (std::size_t i = 0; i < obstacle_tracker.track_count(); ++i) {
        const auto& t = obstacle_tracker.track(i);
        const double d = (t.position_mm - truth).squaredNorm();
        if (t.confirmed && d < best_track) best_track = d, nearest = &t;
      }
      if (!nearest) continue;
      obstacle_tracked.push_back(best_track / 1e6);
      if (obstacle_ids[k] != 0 && obstacle_ids[k] != nearest->id) ++r.obstacle_id_switches;
      obstacle_ids[k] = nearest->id;
    }
  }
  r.raw_position_rmse_m = rms(raw);
  r.tracker_position_rmse_m = rms(tracked);
  r.tracker_ground_rmse_m = rms(ground);
  r.tracker_velocity_rmse_mps = rms(velocity);
  r.reference_position_rmse_m = rms(ref);
  r.reference_velocity_rmse_mps = rms(ref_velocity);
  r.coasting_rmse_m = rms(coasting);
  r.frames_to_confirm = first_detected >= 0 && confirmed_at >= 0 ? confirmed_at - first_detected : -1;
  r.ball_track_ids = static_cast<int>(ball_ids.size());
  r.obstacles = frames.empty() ? 0 : static_cast<int>(frames.front().obstacle_truth.size());
  r.obstacle_raw_rmse_m = rms(obstacle_raw);
  r.obstacle_tracker_rmse_m = rms(obstacle_tracked);

  // The second pass: the same detections with false balls, and the confirmed tracks they make.
  const auto injected = false_balls(frames.size(), options.false_positive_rate, options.seed);
  parvis::BallTracker noisy(ball_config);
  std::vector<int> near_ball, confirmed;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    std::vector<parvis::BallMeasurement> ms = frames[f].balls;
    for (const auto& fp : injected[f]) ms.push_back(fp);
    r.injected_false_positives += static_cast<int>(injected[f].size());
    noisy.update(frames[f].time_s, frames[f].robot, ms);
    for (std::size_t i = 0; i < noisy.track_count(); ++i) {
      const auto& t = noisy.track(i);
      if (frames[f].ball_exists && (t.position_mm - frames[f].ball_truth).squaredNorm() < 4 * r2)
        near_ball.push_back(t.id);
      if (t.confirmed) confirmed.push_back(t.id);
    }
  }
  r.false_confirmed_tracks = tracking_detail::tracks_never_near(confirmed, near_ball);
  r.detector_false_confirmed_tracks = tracking_detail::tracks_never_near(clean_confirmed, clean_near_ball);
  return r;
}

}  // namespace parvis_examples
