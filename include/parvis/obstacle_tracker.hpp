#pragma once
// Obstacle tracking (docs/pipelines/tracking.md): robots and people on the ground, each a
// constant-velocity Kalman filter over (x, y, vx, vy) in the ground-fixed frame of tracking.hpp,
// with an id kept across frames. Several detections are assigned to several tracks by global
// nearest neighbour: the gated (Mahalanobis) pairs are taken cheapest first, each track and each
// detection once. Confirmation, coasting and dropping follow the ball tracker's rules.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "parvis/tracking.hpp"

namespace parvis {

struct ObstacleTrackerConfig {
  double acceleration_noise_mmps2 = 1500;  // white acceleration, standard deviation (robots brake and turn hard)
  double gate_chi2 = 25;                   // 2 degrees of freedom: a true measurement falls outside once in 270,000
  int confirm_hits = 3;
  int tentative_misses = 1;
  double max_unseen_s = 1.0;
  double initial_speed_sigma_mmps = 2000;
  int max_tracks = 32;
  int max_measurements = 64;

  void validate(const char* function, const char* prefix = "config.") const;
};

struct ObstacleTrack {
  int id = 0;  // 1, 2, ... never reused by one tracker
  bool confirmed = false;
  Eigen::Vector2d position_mm{0, 0};
  Eigen::Vector2d velocity_mmps{0, 0};
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();
  double confidence = 0;  // as BallTrack::confidence
  int hits = 0, frames = 0;
  double first_seen_s = 0, last_seen_s = 0;
  int last_measurement = -1;  // index of this frame's measurement assigned to it, -1 when none
};

class ObstacleTracker {
 public:
  explicit ObstacleTracker(const ObstacleTrackerConfig& config = {});

  // As BallTracker::update: time must advance, everything is checked before the state changes.
  void update(double time_s, const GroundPose& robot, const ObstacleMeasurement* measurements, std::size_t count);
  void update(double time_s, const GroundPose& robot, const std::vector<ObstacleMeasurement>& measurements) {
    update(time_s, robot, measurements.data(), measurements.size());
  }

  std::size_t track_count() const { return tracks_.size(); }
  const ObstacleTrack& track(std::size_t i) const;  // oldest first; Error for i >= track_count()
  // The track with this id, or nullptr.
  const ObstacleTrack* find(int id) const;
  // A track's position at an absolute time_s >= the last update (constant velocity).
  Eigen::Vector2d predict(const ObstacleTrack& track, double time_s) const;

  double time_s() const { return time_s_; }
  const ObstacleTrackerConfig& config() const { return config_; }
  long long dropped_measurements() const { return dropped_; }
  void reset();

  struct Track {
    ObstacleTrack out;
    Eigen::Vector4d x;
    Eigen::Matrix4d P;
    int misses = 0;
  };

 private:
  void start_track(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, double time_s, int index);
  detail::TrackRules rules() const;

  ObstacleTrackerConfig config_;
  std::vector<Track> tracks_;
  std::vector<Eigen::Vector2d> z_;
  std::vector<Eigen::Matrix2d> R_;
  std::vector<detail::GatedPair> pairs_;
  std::vector<char> measurement_used_;
  double time_s_ = 0;
  bool started_ = false;
  int next_id_ = 1;
  long long dropped_ = 0;
};

}  // namespace parvis
