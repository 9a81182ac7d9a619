// Sequences: closed-form motions of scene objects and of the observer (docs/sim/sequences.md).
#include "parvis/sim/sequence.hpp"

#include <cmath>
#include <iterator>
#include <limits>

#include "parvis/error.hpp"

namespace parvis::sim {

namespace {

constexpr double max_duration_s = 600;
constexpr double max_rate_hz = 1000;
// A ball with restitution near 1 and a tiny min_bounce_speed would bounce millions of times;
// no real kick does more than a handful.
constexpr int max_bounces = 1000;

[[noreturn]] void fail(const std::string& key, const std::string& problem) {
  detail::throw_error("sim sequence: '" + key + "' " + problem);
}

std::string number(double v) {
  std::string s = std::to_string(v);
  return "(is " + s + ")";
}

void require_finite(float v, const std::string& key) {
  if (!std::isfinite(v)) fail(key, "must be finite");
}

float ball_radius(const Object& o) { return o.size.x() / 2; }

// The free flights of a ballistic ball and where it starts rolling, all in double.
struct Flight {
  double t0;
  Eigen::Vector3d p0;  // z = radius after a bounce
  Eigen::Vector2d h;   // horizontal velocity
  double vz;
};
struct Ballistic {
  std::vector<Flight> flights;
  double roll_t = 0;
  Eigen::Vector3d roll_p{0, 0, 0};
  Eigen::Vector2d roll_v{0, 0};
  std::vector<GroundContact> contacts;
};

Ballistic solve_ballistic(const Motion& m, const Object& o, const std::string& key) {
  const double g = m.gravity, r = ball_radius(o);
  Ballistic b;
  double t = 0;
  Eigen::Vector3d p = o.centre.cast<double>();
  Eigen::Vector2d h(m.velocity.x(), m.velocity.y());
  double vz = m.velocity.z();
  for (int bounce = 0;; ++bounce) {
    if (bounce > max_bounces)
      fail(key,
           "bounces more than " + std::to_string(max_bounces) + " times (raise min_bounce_speed or lower restitution)");
    b.flights.push_back({t, p, h, vz});
    // z(tau) = z0 + vz tau - g tau^2 / 2 reaches the radius at the larger root.
    const double tau = (vz + std::sqrt(vz * vz + 2 * g * std::max(0.0, p.z() - r))) / g;
    t += tau;
    p.head<2>() += h * tau;
    p.z() = r;
    const double out = -m.restitution * (vz - g * tau);
    h *= m.bounce_friction;
    const bool bounces = out >= m.min_bounce_speed;
    GroundContact c;
    c.time = t;
    c.position = p.cast<float>();
    c.bounced = bounces;
    b.contacts.push_back(c);
    if (!bounces) break;
    vz = out;
  }
  b.roll_t = t;
  b.roll_p = p;
  b.roll_v = h;
  return b;
}

// Straight-line rolling from p0 at speed |v0| falling by `decel` until it stops.
void roll(const Eigen::Vector3d& p0, const Eigen::Vector2d& v0, double decel, double tau, Eigen::Vector3d& p,
          Eigen::Vector3d& v) {
  const double speed = v0.norm();
  p = p0;
  v.setZero();
  if (speed == 0) return;
  const Eigen::Vector2d u = v0 / speed;
  const double stop = decel > 0 ? speed / decel : std::numeric_limits<double>::infinity();
  const double s = std::min(tau, stop);
  p.head<2>() += u * (speed * s - decel * s * s / 2);
  if (tau < stop) v.head<2>() = u * (speed - decel * tau);
}

void check_motion(const Motion& m, const Scene& scene, std::size_t object_index, const std::string& key) {
  const Object& o = scene.objects[object_index];
  for (int i = 0; i < 3; ++i) require_finite(m.velocity[i], key + ".velocity");
  for (auto [name, value] : {std::pair<const char*, float>{"yaw_rate", m.yaw_rate},
                             {"deceleration", m.deceleration},
                             {"gravity", m.gravity},
                             {"restitution", m.restitution},
                             {"bounce_friction", m.bounce_friction},
                             {"min_bounce_speed", m.min_bounce_speed}})
    require_finite(value, key + "." + name);
  if (m.deceleration < 0) fail(key + ".deceleration", "must be >= 0 " + number(m.deceleration));
  if (m.gravity < 0) fail(key + ".gravity", "must be >= 0 " + number(m.gravity));
  if (!(m.restitution >= 0 && m.restitution < 1))
    fail(key + ".restitution", "must be in [0, 1) " + number(m.restitution));
  if (!(m.bounce_friction >= 0 && m.bounce_friction <= 1))
    fail(key + ".bounce_friction", "must be in [0, 1] " + number(m.bounce_friction));
  if (!(m.min_bounce_speed > 0)) fail(key + ".min_bounce_speed", "must be > 0 " + number(m.min_bounce_speed));
  switch (m.kind) {
    case Motion::Kind::linear:
      if (m.velocity.z() != 0) fail(key + ".velocity", "must have z = 0 for a linear motion");
      if (m.deceleration != 0) fail(key + ".deceleration", "must be 0 for a linear motion (use rolling)");
      return;
    case Motion::Kind::rolling:
      if (m.velocity.z() != 0) fail(key + ".velocity", "must have z = 0 for a rolling motion");
      if (m.yaw_rate != 0) fail(key + ".yaw_rate", "must be 0 for a rolling motion");
      return;
    case Motion::Kind::ballistic:
      if (m.yaw_rate != 0) fail(key + ".yaw_rate", "must be 0 for a ballistic motion");
      if (o.type != ObjectClass::ball)
        fail(key + ".kind",
             std::string("is ballistic, which only a ball can be ('") + m.object + "' is a " + to_string(o.type) + ")");
      if (!(m.gravity > 0)) fail(key + ".gravity", "must be > 0 for a ballistic motion");
      if (!(o.centre.z() >= ball_radius(o)))
        fail(key + ".object", "'" + m.object + "' starts below its radius (centre z " + std::to_string(o.centre.z()) +
                                  " < " + std::to_string(ball_radius(o)) + ")");
      return;
  }
  fail(key + ".kind", "is not one of linear, rolling, ballistic");
}

std::size_t find_object(const Scene& scene, const std::string& name, const std::string& key) {
  std::size_t found = scene.objects.size();
  if (name.empty()) fail(key, "is empty");
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].name != name) continue;
    if (found != scene.objects.size()) fail(key, "'" + name + "' names more than one scene object");
    found = i;
  }
  if (found == scene.objects.size()) fail(key, "'" + name + "' is no scene object");
  return found;
}

ObjectState state_of(const Sequence& s, const Motion* m, std::size_t index, double t) {
  const Object& o = s.scene.objects[index];
  ObjectState st;
  st.position = o.centre;
  st.yaw = o.yaw;
  if (m == nullptr) return st;
  Eigen::Vector3d p = o.centre.cast<double>(), v(0, 0, 0);
  switch (m->kind) {
    case Motion::Kind::linear:
      v = m->velocity.cast<double>();
      p += v * t;
      st.yaw = static_cast<float>(o.yaw + double{m->yaw_rate} * t);
      break;
    case Motion::Kind::rolling:
      roll(o.centre.cast<double>(), Eigen::Vector2d(m->velocity.x(), m->velocity.y()), m->deceleration, t, p, v);
      break;
    case Motion::Kind::ballistic: {
      const Ballistic b = solve_ballistic(*m, o, "motions");
      if (t >= b.roll_t) {
        roll(b.roll_p, b.roll_v, m->deceleration, t - b.roll_t, p, v);
        break;
      }
      std::size_t k = 0;
      while (k + 1 < b.flights.size() && b.flights[k + 1].t0 <= t) ++k;
      const Flight& f = b.flights[k];
      const double tau = t - f.t0, g = m->gravity;
      p = f.p0;
      p.head<2>() += f.h * tau;
      p.z() += f.vz * tau - g * tau * tau / 2;
      // Rounding must not sink the ball into the ground just before a touchdown.
      p.z() = std::max(p.z(), double{ball_radius(o)});
      v << f.h, f.vz - g * tau;
      st.in_air = p.z() > ball_radius(o);
      break;
    }
  }
  st.position = p.cast<float>();
  st.velocity = v.cast<float>();
  return st;
}

void check_time(double t, const char* function) {
  detail::require(std::isfinite(t) && t >= 0, function, "t", [&] { return "must be finite and >= 0 " + number(t); });
}

}  // namespace

const char* to_string(Motion::Kind kind) {
  static constexpr const char* names[] = {"linear", "rolling", "ballistic"};
  const auto i = static_cast<std::size_t>(kind);
  return i < std::size(names) ? names[i] : "?";
}

Motion::Kind motion_kind_from_string(const std::string& text) {
  for (Motion::Kind k : {Motion::Kind::linear, Motion::Kind::rolling, Motion::Kind::ballistic})
    if (text == to_string(k)) return k;
  detail::throw_error("sim: motion kind '" + text + "' is not one of linear, rolling, ballistic");
}

int Sequence::frame_count() const {
  validate();
  // The epsilon keeps a duration such as 0.1 s at 30 Hz from losing its last frame to rounding.
  return static_cast<int>(std::floor(duration_s * rate_hz + 1e-9)) + 1;
}

double Sequence::time_of(int frame) const {
  const int n = frame_count();
  detail::require(frame >= 0 && frame < n, "sim::Sequence::time_of", "frame",
                  [&] { return "is " + std::to_string(frame) + ", outside [0, " + std::to_string(n) + ")"; });
  return frame / rate_hz;
}

void Sequence::validate() const {
  if (!(std::isfinite(rate_hz) && rate_hz > 0 && rate_hz <= max_rate_hz))
    fail("rate_hz", "must be > 0 and at most " + std::to_string(static_cast<int>(max_rate_hz)) + " " + number(rate_hz));
  if (!(std::isfinite(duration_s) && duration_s > 0 && duration_s <= max_duration_s))
    fail("duration_s", "must be > 0 and at most 600 " + number(duration_s));
  require_finite(observer_motion.vx, "observer_motion.vx");
  require_finite(observer_motion.vy, "observer_motion.vy");
  require_finite(observer_motion.yaw_rate, "observer_motion.yaw_rate");
  std::vector<bool> moved(scene.objects.size(), false);
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const std::string key = "motions[" + std::to_string(i) + "]";
    const std::size_t index = find_object(scene, motions[i].object, key + ".object");
    if (moved[index]) fail(key + ".object", "'" + motions[i].object + "' already has a motion");
    moved[index] = true;
    check_motion(motions[i], scene, index, key);
    if (motions[i].kind == Motion::Kind::ballistic) (void)solve_ballistic(motions[i], scene.objects[index], key);
  }
}

const Motion* Sequence::motion_of(std::size_t object_index) const {
  detail::require(object_index < scene.objects.size(), "sim::Sequence::motion_of", "object_index", [&] {
    return "is " + std::to_string(object_index) + ", the scene has " + std::to_string(scene.objects.size()) +
           " objects";
  });
  const std::string& object = scene.objects[object_index].name;
  if (object.empty()) return nullptr;
  for (const Motion& m : motions)
    if (m.object == object) return &m;
  return nullptr;
}

ObjectState Sequence::state_at(std::size_t object_index, double t) const {
  detail::require(object_index < scene.objects.size(), "sim::Sequence::state_at", "object_index", [&] {
    return "is " + std::to_string(object_index) + ", the scene has " + std::to_string(scene.objects.size()) +
           " objects";
  });
  check_time(t, "sim::Sequence::state_at");
  validate();
  return state_of(*this, motion_of(object_index), object_index, t);
}

Observer Sequence::observer_at(double t) const {
  check_time(t, "sim::Sequence::observer_at");
  validate();
  Observer o = scene.observer;
  o.x = static_cast<float>(o.x + double{observer_motion.vx} * t);
  o.y = static_cast<float>(o.y + double{observer_motion.vy} * t);
  o.heading = static_cast<float>(o.heading + double{observer_motion.yaw_rate} * t);
  return o;
}

Scene Sequence::scene_at(double t) const {
  check_time(t, "sim::Sequence::scene_at");
  validate();
  Scene out = scene;
  out.observer = observer_at(t);
  for (std::size_t i = 0; i < out.objects.size(); ++i) {
    const ObjectState st = state_of(*this, motion_of(i), i, t);
    out.objects[i].centre = st.position;
    out.objects[i].yaw = st.yaw;
  }
  return out;
}

std::vector<GroundContact> Sequence::ground_contacts(std::size_t object_index) const {
  const Motion* m = motion_of(object_index);
  validate();
  if (m == nullptr || m->kind != Motion::Kind::ballistic) return {};
  return solve_ballistic(*m, scene.objects[object_index], "motions").contacts;
}

std::size_t Sequence::index_of(const std::string& object) const {
  std::size_t found = scene.objects.size();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].name != object) continue;
    detail::require(found == scene.objects.size(), "sim::Sequence::index_of", "object",
                    [&] { return "'" + object + "' names more than one scene object"; });
    found = i;
  }
  detail::require(found < scene.objects.size(), "sim::Sequence::index_of", "object",
                  [&] { return "'" + object + "' is no scene object"; });
  return found;
}

// ---------------------------------------------------------------------------------------------
// The built-in tracking sequences. The observer stands at the field's centre spot looking along +x
// (unless it drives), camera on the default mount (700 mm up, pitched 0.26 rad down): the depth
// camera sees about +-35 degrees sideways and from 15 degrees up to 45 degrees down, so a ball on
// the ground is in view from about 0.7 m on and, 3 m ahead, 2.1 m to either side.

namespace {

Sequence base(const std::string& name) {
  Sequence s;
  s.name = name;
  s.scene.observer = {0, 0, 0};
  s.scene.mount = {0, 0, 700, 0, 0.26f, 0};
  s.rate_hz = 30;
  s.duration_s = 3;
  return s;
}

Motion motion(const std::string& object, Motion::Kind kind, Eigen::Vector3f velocity) {
  Motion m;
  m.object = object;
  m.kind = kind;
  m.velocity = velocity;
  return m;
}

Object named(Object o, const std::string& name) {
  o.name = name;
  return o;
}

Sequence rolling() {
  Sequence s = base("rolling");
  s.scene.objects.push_back(named(make_ball(3000, 1400, 110), "ball"));
  Motion m = motion("ball", Motion::Kind::rolling, {-200, -1400, 0});
  m.deceleration = 400;
  s.motions.push_back(m);
  return s;
}

Sequence lob() {
  Sequence s = base("lob");
  s.scene.objects.push_back(named(make_ball(2500, 1300, 110), "ball"));
  // vz = sqrt(2 g 890) puts the centre's apex at 1000 mm. Restitution 0.45 gives outgoing vertical
  // speeds of 1881 and 846 mm/s at the first two touchdowns and 381 (< 500) at the third, where it rolls.
  Motion m = motion("ball", Motion::Kind::ballistic, {600, -1000, 4179});
  m.restitution = 0.45f;
  m.deceleration = 400;
  s.motions.push_back(m);
  return s;
}

Sequence pass_behind_robot() {
  Sequence s = base("pass_behind_robot");
  s.scene.objects.push_back(named(make_robot(3000, 0, 0, {30, 30, 30}), "robot"));
  // The robot hides a ball rolling 4 m away while its centre is within about 270 mm of the line of sight.
  s.scene.objects.push_back(named(make_ball(4000, 900, 110), "ball"));
  Motion m = motion("ball", Motion::Kind::rolling, {0, -600, 0});
  m.deceleration = 40;
  s.motions.push_back(m);
  return s;
}

Sequence robots_crossing() {
  Sequence s = base("robots_crossing");
  // Both paths run through (3400, 500): robot_a (driving right across the view) at t = 1 s,
  // robot_b (driving away, turning) at t = 2.5 s; the centres stay 758 mm or more apart, more than
  // the two half diagonals (736 mm), so they never touch. Around t = 1.2 s robot_b passes in front
  // of robot_a; it is the lower of the two (650 mm) so that robot_a's top stays in view above it.
  s.scene.objects.push_back(named(make_robot(3400, 1700, -1.5708f, {200, 0, 200}), "robot_a"));
  s.scene.objects.push_back(named(make_robot(1775, 0, 0.2985f, {0, 170, 220}, {520, 520, 650}), "robot_b"));
  s.motions.push_back(motion("robot_a", Motion::Kind::linear, {0, -1200, 0}));
  Motion b = motion("robot_b", Motion::Kind::linear, {650, 200, 0});
  b.yaw_rate = 0.3f;
  s.motions.push_back(b);
  return s;
}

Sequence observer_moving() {
  Sequence s = base("observer_moving");
  s.observer_motion = {500, 0, 0.15f};
  s.scene.objects.push_back(named(make_ball(3000, -800, 110), "ball"));
  s.scene.objects.push_back(named(make_robot(4000, 1200, 0.5f, {0, 170, 220}), "robot"));
  Motion m = motion("ball", Motion::Kind::rolling, {300, 900, 0});
  m.deceleration = 200;
  s.motions.push_back(m);
  return s;
}

Sequence person_walking() {
  Sequence s = base("person_walking");
  s.scene.objects.push_back(named(make_person(3500, 1500), "person"));
  s.motions.push_back(motion("person", Motion::Kind::linear, {0, -1000, 0}));
  return s;
}

}  // namespace

std::vector<Sequence> tracking_sequences() {
  return {rolling(), lob(), pass_behind_robot(), robots_crossing(), observer_moving(), person_walking()};
}

Sequence tracking_sequence(const std::string& name) {
  for (Sequence& s : tracking_sequences())
    if (s.name == name) return s;
  detail::throw_error("sim::tracking_sequence: name '" + name + "' is not a tracking sequence");
}

}  // namespace parvis::sim
