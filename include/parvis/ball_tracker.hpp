#pragma once
// Ball tracking with prediction (docs/pipelines/tracking.md): the pipelines' ball detections in, the
// ball's position, velocity and where it is going out. Host code on Eigen, no executor: a frame's
// update costs microseconds, and a warm tracker allocates nothing.
//
// Each track is an interacting-multiple-model filter of two models over the state (position,
// velocity) in the ground-fixed frame of tracking.hpp:
//  - rolling: the centre at the ball's radius, slowing at the physics' rolling deceleration;
//  - free: the path of ball_motion.hpp (flight under gravity, bounces, then rolling). Entering it
//    from rolling adds the velocity uncertainty of a kick, so a lob or a sudden pass is followed
//    from its first frames instead of being lost to the gate.
// Measurements are gated by their Mahalanobis distance under either model and assigned greedily,
// nearest first. A new track is tentative until it was seen in `confirm_hits` frames; a tentative
// track that misses more than `tentative_misses` frames in a row is dropped, so a one-frame false
// positive never becomes a ball. A confirmed track coasts on its prediction, its covariance growing,
// for `max_unseen_s` without a measurement (a ball behind a robot), then it is dropped.

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "parvis/ball_motion.hpp"
#include "parvis/tracking.hpp"

namespace parvis {

struct BallTrackerConfig {
  BallPhysics physics;
  double rolling_noise_mmps2 = 800;     // white acceleration of a rolling ball (bumps, spin), standard deviation
  double free_noise_mmps2 = 800;        // the same in flight (drag, spin)
  double kick_speed_sigma_mmps = 4000;  // the speed a kick may give, in each axis
  double kick_rate_hz = 1.0;    // how often a rolling ball is expected to be kicked (the models' switching rate)
  double settle_rate_hz = 1.0;  // how often the free model hands back to rolling
  double gate_chi2 = 25;        // 3 degrees of freedom: a true measurement falls outside once in 65,000
  int confirm_hits = 3;
  int tentative_misses = 1;
  double max_unseen_s = 1.5;
  double initial_speed_sigma_mmps = 3000;  // a new track's velocity is unknown
  double in_air_probability = 0.5;         // the free model's share above which a ball high enough is in the air
  int max_tracks = 8;
  int max_measurements = 32;  // per update; more is an error, not a silent cut

  // Throws parvis::Error "<function>: <prefix><field> ..." for the first value out of range.
  void validate(const char* function, const char* prefix = "config.") const;
};

struct BallTrack {
  int id = 0;  // 1, 2, ... in the order tracks were started; never reused by one tracker
  bool confirmed = false;
  Eigen::Vector3d position_mm{0, 0, 0};  // ground-fixed frame
  Eigen::Vector3d velocity_mmps{0, 0, 0};
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();  // (position, velocity)
  bool in_air = false;
  double free_probability = 0;  // the free model's share
  // seen share (frames with a measurement / frames since the track started) times recency
  // (1 - unseen time / max_unseen_s): 1 for a ball seen in every frame, falling while it is hidden.
  double confidence = 0;
  int hits = 0;    // frames with a measurement
  int frames = 0;  // frames since the track started
  double first_seen_s = 0, last_seen_s = 0;
};

struct BallLanding {
  Eigen::Vector3d position_mm{0, 0, 0};  // the centre when the ball next touches the ground
  double time_s = 0;                     // absolute, on the clock of update()
};

class BallTracker {
 public:
  explicit BallTracker(const BallTrackerConfig& config = {});

  // One frame: predicts every track to time_s, assigns the measurements (robot frame, robot at
  // `robot`), updates, confirms, drops and starts tracks. time_s must be later than the last
  // update's (the first update may be at any time); everything is checked before the state
  // changes, so a refused call leaves the tracker as it was. Raises parvis::Error naming the
  // argument for a time that does not advance, a non-finite pose or measurement, a covariance that
  // is not symmetric positive definite, or more than config.max_measurements measurements.
  void update(double time_s, const GroundPose& robot, const BallMeasurement* measurements, std::size_t count);
  void update(double time_s, const GroundPose& robot, const std::vector<BallMeasurement>& measurements) {
    update(time_s, robot, measurements.data(), measurements.size());
  }

  std::size_t track_count() const { return tracks_.size(); }
  const BallTrack& track(std::size_t i) const;  // Error for i >= track_count()
  // The confirmed track with the highest confidence (the oldest among equals), or nullptr.
  const BallTrack* ball() const;

  // ball()'s state at an absolute time_s >= the last update, along ball_motion.hpp's path. Error
  // when there is no ball or the time lies before the last update.
  BallState predict(double time_s) const;
  // Where and when ball() next touches the ground, if it is in the air.
  std::optional<BallLanding> landing() const;
  // Where and when ball() crosses the segment a-b (ground frame), within horizon_s from now; the
  // time is absolute.
  std::optional<BallLineCrossing> line_crossing(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                                double horizon_s = 10.0) const;

  double time_s() const { return time_s_; }
  const BallTrackerConfig& config() const { return config_; }
  // Measurements that started no track because max_tracks confirmed or older tracks held every slot.
  long long dropped_measurements() const { return dropped_; }
  void reset();

  struct Filter {  // one model's estimate
    Eigen::Matrix<double, 6, 1> x;
    Eigen::Matrix<double, 6, 6> P;
  };
  struct Track {
    BallTrack out;
    Filter model[2];  // 0 rolling, 1 free
    double mu[2] = {1, 0};
    int misses = 0;
  };

 private:
  void predict_tracks(double dt);
  void start_track(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double time_s);
  void correct_track(Track& t, const Eigen::Vector3d& z, const Eigen::Matrix3d& R) const;
  void publish(Track& t) const;
  const Track* best() const;
  detail::TrackRules rules() const;

  BallTrackerConfig config_;
  std::vector<Track> tracks_;
  std::vector<Eigen::Vector3d> z_;  // this frame's measurements in the ground frame
  std::vector<Eigen::Matrix3d> R_;
  std::vector<detail::GatedPair> pairs_;
  std::vector<char> measurement_used_;
  double time_s_ = 0;
  bool started_ = false;
  int next_id_ = 1;
  long long dropped_ = 0;
};

}  // namespace parvis
