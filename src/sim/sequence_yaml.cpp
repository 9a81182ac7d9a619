// The simulator's sequence file: YAML through cv::FileStorage (format in docs/sim/sequences.md).
// It nests a whole scene mapping and reads it with the scene format's own reader.
#include <cmath>
#include <fstream>
#include <limits>

#include <opencv2/core.hpp>

#include "parvis/error.hpp"
#include "parvis/sim/sequence.hpp"
#include "models/read_file.hpp"
#include "models/storage_text.hpp"
#include "sim/scene_yaml.hpp"

namespace parvis::sim {

namespace {

constexpr const char* format_name = "parvis-sim-sequence";
constexpr int format_version = 1;

using scene_yaml::check_keys;
using scene_yaml::fail;
using scene_yaml::join;
using scene_yaml::read;
using scene_yaml::read_string;

// The scene helpers throw "sim scene: '<key>' ..."; inside a sequence file the same problem reads
// "sim sequence: '<prefix><key>' ...".
template <typename F>
auto as_sequence(const std::string& prefix, F&& f) {
  try {
    return f();
  } catch (const parvis::Error& e) {
    const std::string message = e.what();
    const std::string head = "parvis: sim scene: '";
    if (message.compare(0, head.size(), head) != 0) throw;
    parvis::detail::throw_error("sim sequence: '" + prefix + message.substr(head.size()));
  }
}

// rate_hz and duration_s are doubles: a float would not give 29.97 back.
void read(const cv::FileNode& map, const char* key, double& value) {
  const cv::FileNode node = map[key];
  if (node.empty()) fail(key, "is missing");
  if (!node.isReal() && !node.isInt()) fail(key, "must be a number");
  value = static_cast<double>(node);
  if (!std::isfinite(value)) fail(key, "must be finite");
}

Motion read_motion(const cv::FileNode& node, const std::string& path) {
  check_keys(node, path,
             {"object", "kind", "velocity", "yaw_rate", "deceleration", "gravity", "restitution", "bounce_friction",
              "min_bounce_speed"});
  Motion m;
  m.object = read_string(node, path, "object", true);
  const std::string kind = read_string(node, path, "kind", true);
  try {
    m.kind = motion_kind_from_string(kind);
  } catch (const parvis::Error&) {
    fail(path + ".kind", "is '" + kind + "', not one of linear, rolling, ballistic");
  }
  read(node, path, "velocity", m.velocity, true);
  read(node, path, "yaw_rate", m.yaw_rate, false);
  read(node, path, "deceleration", m.deceleration, false);
  read(node, path, "gravity", m.gravity, false);
  read(node, path, "restitution", m.restitution, false);
  read(node, path, "bounce_friction", m.bounce_friction, false);
  read(node, path, "min_bounce_speed", m.min_bounce_speed, false);
  return m;
}

Sequence read_sequence(const cv::FileNode& root) {
  Sequence s;
  as_sequence("", [&] {
    check_keys(root, "", {"format", "version", "name", "rate_hz", "duration_s", "observer_motion", "motions", "scene"});
    if (read_string(root, "", "format", true) != format_name) fail("format", std::string("must be ") + format_name);
    float version = 0;
    read(root, "", "version", version, true);
    if (version != format_version) fail("version", "must be " + std::to_string(format_version));
    s.name = read_string(root, "", "name", false);
    read(root, "rate_hz", s.rate_hz);
    read(root, "duration_s", s.duration_s);
    const cv::FileNode observer = root["observer_motion"];
    if (!observer.empty()) {
      check_keys(observer, "observer_motion", {"vx", "vy", "yaw_rate"});
      read(observer, "observer_motion", "vx", s.observer_motion.vx, false);
      read(observer, "observer_motion", "vy", s.observer_motion.vy, false);
      read(observer, "observer_motion", "yaw_rate", s.observer_motion.yaw_rate, false);
    }
    const cv::FileNode motions = root["motions"];
    if (motions.empty()) fail("motions", "is missing");
    if (!motions.isSeq()) fail("motions", "must be a sequence");
    // One motion per object at most: more entries than a scene can hold are refused before reading.
    if (motions.size() >= 1000000) fail("motions", "has too many entries");
    for (int i = 0; i < static_cast<int>(motions.size()); ++i)
      s.motions.push_back(read_motion(motions[i], "motions[" + std::to_string(i) + "]"));
    if (root["scene"].empty()) fail("scene", "is missing");
    if (!root["scene"].isMap()) fail("scene", "must be a map");
    return 0;
  });
  s.scene = as_sequence("scene.", [&] { return scene_yaml::read_scene(root["scene"]); });
  s.validate();
  return s;
}

}  // namespace

std::string Sequence::to_yaml() const {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "format" << format_name << "version" << format_version;
  if (!name.empty()) fs << "name" << name;
  fs << "rate_hz" << rate_hz << "duration_s" << duration_s;
  fs << "observer_motion"
     << "{"
     << "vx" << observer_motion.vx << "vy" << observer_motion.vy << "yaw_rate" << observer_motion.yaw_rate << "}";
  fs << "motions"
     << "[";
  for (const Motion& m : motions) {
    fs << "{"
       << "object" << m.object << "kind" << to_string(m.kind);
    fs << "velocity"
       << "[:" << m.velocity.x() << m.velocity.y() << m.velocity.z() << "]";
    fs << "yaw_rate" << m.yaw_rate << "deceleration" << m.deceleration << "gravity" << m.gravity << "restitution"
       << m.restitution << "bounce_friction" << m.bounce_friction << "min_bounce_speed" << m.min_bounce_speed << "}";
  }
  fs << "]";
  fs << "scene"
     << "{";
  scene_yaml::write_scene(fs, scene);
  fs << "}";
  return fs.releaseAndGetString();
}

Sequence Sequence::parse(const std::string& text) {
  cv::FileStorage fs;
  parvis::detail::open_storage_text(fs, text, "sim sequence", parvis::detail::StorageSyntax::yaml_only);
  try {
    return read_sequence(fs.root());
  } catch (const parvis::Error&) {
    throw;
  } catch (const std::exception& e) {
    parvis::detail::throw_error(std::string("sim sequence: unreadable value (") + e.what() + ")");
  }
}

void Sequence::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  parvis::detail::require(out.good(), "sim::Sequence::save", "path", "'" + path + "' cannot be written");
  out << to_yaml();
  parvis::detail::require(out.good(), "sim::Sequence::save", "path", "'" + path + "': write failed");
}

Sequence Sequence::load(const std::string& path) {
  const std::string text = parvis::detail::read_file(path, "sim::Sequence::load", parvis::detail::max_scene_file_bytes);
  try {
    return parse(text);
  } catch (const parvis::Error& e) {
    throw parvis::Error(std::string(e.what()) + " (in " + path + ")");
  }
}

}  // namespace parvis::sim
