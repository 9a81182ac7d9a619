#pragma once
// Simulated sequences (docs/sim/sequences.md): a scene at t = 0, how its objects and the observer
// move, and the frame times. Every state is a closed form of t (no numeric integration), so that a
// tracker's output can be compared against exact ground truth at any frame.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "parvis/sim/scene.hpp"

namespace parvis::sim {

// How one scene object moves from t = 0 (its scene position is its t = 0 position).
struct Motion {
  // linear: constant velocity and turn rate (robots, people). rolling: straight line, speed falling
  // by `deceleration` until it stops. ballistic: parabolas under gravity with bounces, then rolling.
  enum class Kind : std::uint8_t { linear, rolling, ballistic };
  std::string object;  // the scene object's name (must exist, once)
  Kind kind = Kind::linear;
  Eigen::Vector3f velocity{0, 0, 0};  // field frame, mm/s at t = 0 (rolling/linear: z must be 0)
  float yaw_rate = 0;                 // linear: rad/s about z (robots turning)
  float deceleration = 0;  // rolling, and ballistic after its last bounce: mm/s^2, against the velocity, until it stops
  float gravity = 9810;    // ballistic: mm/s^2, > 0
  float restitution = 0.6f;      // ballistic: share of the vertical speed kept at a bounce, [0, 1)
  float bounce_friction = 0.9f;  // ballistic: share of the horizontal speed kept at a bounce, [0, 1]
  float min_bounce_speed = 500;  // ballistic: a bounce whose outgoing vertical speed would be below this (mm/s)
                                 // makes the ball roll; > 0 so that a ball bounces finitely often
};
const char* to_string(Motion::Kind kind);
// Throws parvis::Error naming `text` when it is no kind name.
Motion::Kind motion_kind_from_string(const std::string& text);

// The observing robot drives: velocity in the FIELD frame (mm/s) and a turn rate (rad/s).
struct ObserverMotion {
  float vx = 0, vy = 0, yaw_rate = 0;
};

struct ObjectState {
  Eigen::Vector3f position{0, 0, 0};  // field frame, mm (the object's centre; a ball rests at z = radius)
  Eigen::Vector3f velocity{0, 0, 0};  // mm/s (right after a bounce at a bounce's instant)
  float yaw = 0;
  bool in_air = false;  // ballistic and above the ground between bounces
};

// A ball touching down: the time and the centre's position (z = radius).
struct GroundContact {
  double time = 0;
  Eigen::Vector3f position{0, 0, 0};
  bool bounced = false;  // true: it left the ground again; false: it rolls from here
};

struct Sequence {
  std::string name;
  Scene scene;                  // t = 0
  std::vector<Motion> motions;  // objects without a motion stand still
  ObserverMotion observer_motion;
  double rate_hz = 30;
  double duration_s = 3;

  int frame_count() const;          // floor(duration * rate) + 1 frames
  double time_of(int frame) const;  // frame / rate
  // Throws parvis::Error naming the member that is wrong: a rate <= 0, a duration <= 0 or above
  // 600 s, NaN or infinite values, a motion of an unknown or doubly named object, two motions of
  // one object, negative deceleration or gravity, restitution outside [0, 1), bounce friction
  // outside [0, 1], min_bounce_speed <= 0, a ballistic motion of a non-ball or of a ball starting
  // below its radius, or a linear/rolling velocity with z != 0.
  void validate() const;

  // The state of scene.objects[object_index] at time t >= 0 (times past the duration extrapolate).
  ObjectState state_at(std::size_t object_index, double t) const;
  Observer observer_at(double t) const;
  Scene scene_at(double t) const;  // every object and the observer moved to time t
  // Every touchdown of a ballistic object in order (empty for other objects), the last one
  // being where it starts rolling.
  std::vector<GroundContact> ground_contacts(std::size_t object_index) const;
  // The index of the one scene object with that name; parvis::Error naming it when absent or shared.
  std::size_t index_of(const std::string& object) const;
  // The motion of scene.objects[object_index], nullptr when it stands still.
  const Motion* motion_of(std::size_t object_index) const;

  // The YAML format of docs/sim/sequences.md (cv::FileStorage, %YAML:1.0), checked like the
  // scene format: errors name the key path ("sim sequence: 'motions[1].kind' ..."); parse()
  // validates. Round trips are exact.
  static Sequence parse(const std::string& text);
  static Sequence load(const std::string& path);
  std::string to_yaml() const;
  void save(const std::string& path) const;
};

// The tracking sequences, 30 Hz, 3 s each, observer camera on the default mount (docs/sim/sequences.md):
// rolling, lob, pass_behind_robot, robots_crossing, observer_moving, person_walking.
std::vector<Sequence> tracking_sequences();
// One of them by name; parvis::Error naming it when there is none.
Sequence tracking_sequence(const std::string& name);

}  // namespace parvis::sim
