// The simulator's scene file: YAML through cv::FileStorage (format in docs/sim/simulator.md).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>

#include <opencv2/core.hpp>

#include "parvis/error.hpp"
#include "parvis/sim/scene.hpp"
#include "models/read_file.hpp"
#include "models/storage_text.hpp"
#include "sim/scene_yaml.hpp"

namespace parvis::sim {
namespace scene_yaml {

namespace {

constexpr const char* format_name = "parvis-sim-scene";
constexpr int format_version = 1;
constexpr std::size_t max_scene_objects = 1000000;  // as sim::Renderer checks

void write_rgb(cv::FileStorage& fs, const char* key, Rgb c) { fs << key << "[:" << c.r << c.g << c.b << "]"; }

void write_vec(cv::FileStorage& fs, const char* key, const Eigen::Vector3f& v) {
  fs << key << "[:" << v.x() << v.y() << v.z() << "]";
}

}  // namespace

[[noreturn]] void fail(const std::string& key, const std::string& problem) {
  parvis::detail::throw_error("sim scene: '" + key + "' " + problem);
}

// A map's keys must all be known: a misspelt key would otherwise be silently ignored.
void check_keys(const cv::FileNode& node, const std::string& path, std::initializer_list<const char*> allowed) {
  if (!node.isMap()) fail(path, "must be a map");
  for (const std::string& key : node.keys()) {
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }))
      fail(path.empty() ? key : path + "." + key, "is not a known key");
  }
}

std::string join(const std::string& path, const char* key) { return path.empty() ? key : path + "." + key; }

float read_number(const cv::FileNode& node, const std::string& key) {
  if (!node.isReal() && !node.isInt()) fail(key, "must be a number");
  const double v = static_cast<double>(node);
  // A finite double beyond the float range (1e39) would become inf on conversion.
  if (!std::isfinite(v) || std::fabs(v) > std::numeric_limits<float>::max()) fail(key, "must be finite");
  return static_cast<float>(v);
}

// Optional keys keep `value` when absent.
void read(const cv::FileNode& map, const std::string& path, const char* key, float& value, bool required) {
  const cv::FileNode node = map[key];
  if (node.empty()) {
    if (required) fail(join(path, key), "is missing");
    return;
  }
  value = read_number(node, join(path, key));
}

void read(const cv::FileNode& map, const std::string& path, const char* key, Eigen::Vector3f& value, bool required) {
  const cv::FileNode node = map[key];
  const std::string name = join(path, key);
  if (node.empty()) {
    if (required) fail(name, "is missing");
    return;
  }
  if (!node.isSeq() || node.size() != 3) fail(name, "must be a sequence of 3 numbers");
  for (int i = 0; i < 3; ++i) value[i] = read_number(node[i], name);
}

std::string read_string(const cv::FileNode& map, const std::string& path, const char* key, bool required) {
  const cv::FileNode node = map[key];
  if (node.empty()) {
    if (required) fail(join(path, key), "is missing");
    return {};
  }
  if (!node.isString()) fail(join(path, key), "must be a string");
  return static_cast<std::string>(node);
}

namespace {

// The overloads below would hide the exposed ones from the code in this namespace.
using scene_yaml::read;

void read(const cv::FileNode& map, const std::string& path, const char* key, Rgb& value, bool required) {
  const cv::FileNode node = map[key];
  const std::string name = join(path, key);
  if (node.empty()) {
    if (required) fail(name, "is missing");
    return;
  }
  if (!node.isSeq() || node.size() != 3) fail(name, "must be a sequence of 3 integers [r, g, b]");
  std::uint8_t c[3];
  for (int i = 0; i < 3; ++i) {
    if (!node[i].isInt() || static_cast<int>(node[i]) < 0 || static_cast<int>(node[i]) > 255)
      fail(name, "must hold integers 0..255");
    c[i] = static_cast<std::uint8_t>(static_cast<int>(node[i]));
  }
  value = {c[0], c[1], c[2]};
}

void read(const cv::FileNode& map, const std::string& path, const char* key, bool& value) {
  const cv::FileNode node = map[key];
  if (node.empty()) return;
  if (!node.isInt() || (static_cast<int>(node) != 0 && static_cast<int>(node) != 1))
    fail(join(path, key), "must be 0 or 1");
  value = static_cast<int>(node) == 1;
}

Eigen::Vector3f default_size(ObjectClass type) {
  switch (type) {
    case ObjectClass::ball:
      return {220, 220, 220};
    case ObjectClass::robot:
      return {520, 520, 800};
    case ObjectClass::person:
      return {400, 400, 1800};
    case ObjectClass::clutter:
      break;
  }
  return {0, 0, 0};
}

Object read_object(const cv::FileNode& node, const std::string& path) {
  check_keys(node, path, {"type", "name", "centre", "yaw", "size", "colour", "reflectivity"});
  Object o;
  const std::string type = read_string(node, path, "type", true);
  try {
    o.type = object_class_from_string(type);
  } catch (const parvis::Error&) {
    fail(path + ".type", "is '" + type + "', not one of ball, robot, person, clutter");
  }
  o.name = read_string(node, path, "name", false);
  read(node, path, "centre", o.centre, true);
  read(node, path, "yaw", o.yaw, false);
  o.size = default_size(o.type);
  read(node, path, "size", o.size, o.type == ObjectClass::clutter);
  if (!(o.size.minCoeff() > 0)) fail(path + ".size", "must be positive");
  read(node, path, "colour", o.colour, true);
  read(node, path, "reflectivity", o.reflectivity, false);
  if (o.reflectivity > 1) fail(path + ".reflectivity", "must be at most 1 (negative = from the colour)");
  return o;
}

}  // namespace

Scene read_scene(const cv::FileNode& root) {
  check_keys(root, "", {"format", "version", "field", "light", "observer", "camera_mount", "objects"});
  if (read_string(root, "", "format", true) != format_name) fail("format", std::string("must be ") + format_name);
  float version = 0;
  read(root, "", "version", version, true);
  if (version != format_version) fail("version", "must be " + std::to_string(format_version));

  Scene s;
  const cv::FileNode field = root["field"];
  if (!field.empty()) {
    check_keys(field, "field",
               {"length", "width", "border", "line_width", "centre_circle_radius", "penalty_area_depth",
                "penalty_area_width", "goal_area_depth", "goal_area_width", "lines", "grass", "line", "floor"});
    Field& f = s.field;
    for (auto [key, value] : {std::pair<const char*, float*>{"length", &f.length},
                              {"width", &f.width},
                              {"border", &f.border},
                              {"line_width", &f.line_width},
                              {"centre_circle_radius", &f.centre_circle_radius},
                              {"penalty_area_depth", &f.penalty_area_depth},
                              {"penalty_area_width", &f.penalty_area_width},
                              {"goal_area_depth", &f.goal_area_depth},
                              {"goal_area_width", &f.goal_area_width}}) {
      read(field, "field", key, *value, false);
      if (*value < 0) fail(std::string("field.") + key, "must be >= 0");
    }
    read(field, "field", "lines", f.lines);
    read(field, "field", "grass", f.grass, false);
    read(field, "field", "line", f.line, false);
    read(field, "field", "floor", f.floor, false);
  }
  const cv::FileNode light = root["light"];
  if (!light.empty()) {
    check_keys(light, "light", {"direction", "ambient", "background"});
    read(light, "light", "direction", s.light.direction, false);
    read(light, "light", "ambient", s.light.ambient, false);
    read(light, "light", "background", s.light.background, false);
  }
  const cv::FileNode observer = root["observer"];
  if (observer.empty()) fail("observer", "is missing");
  check_keys(observer, "observer", {"x", "y", "heading"});
  read(observer, "observer", "x", s.observer.x, true);
  read(observer, "observer", "y", s.observer.y, true);
  read(observer, "observer", "heading", s.observer.heading, true);
  const cv::FileNode mount = root["camera_mount"];
  if (mount.empty()) fail("camera_mount", "is missing");
  check_keys(mount, "camera_mount", {"x", "y", "height", "yaw", "pitch", "roll"});
  read(mount, "camera_mount", "x", s.mount.x, true);
  read(mount, "camera_mount", "y", s.mount.y, true);
  read(mount, "camera_mount", "height", s.mount.height, true);
  read(mount, "camera_mount", "yaw", s.mount.yaw, true);
  read(mount, "camera_mount", "pitch", s.mount.pitch, true);
  read(mount, "camera_mount", "roll", s.mount.roll, true);
  const cv::FileNode objects = root["objects"];
  if (objects.empty()) fail("objects", "is missing");
  if (!objects.isSeq()) fail("objects", "must be a sequence");
  // The renderer's limit, checked before anything is read so a hostile file cannot make the loader
  // build a million objects first.
  if (objects.size() >= max_scene_objects)
    fail("objects", "has too many objects (" + std::to_string(objects.size()) + "; at most " +
                        std::to_string(max_scene_objects - 1) + ")");
  for (int i = 0; i < static_cast<int>(objects.size()); ++i)
    s.objects.push_back(read_object(objects[i], "objects[" + std::to_string(i) + "]"));
  return s;
}

void write_scene(cv::FileStorage& fs, const Scene& s) {
  fs << "format" << format_name << "version" << format_version;
  const Field& f = s.field;
  fs << "field"
     << "{"
     << "length" << f.length << "width" << f.width << "border" << f.border << "line_width" << f.line_width
     << "centre_circle_radius" << f.centre_circle_radius << "penalty_area_depth" << f.penalty_area_depth
     << "penalty_area_width" << f.penalty_area_width << "goal_area_depth" << f.goal_area_depth << "goal_area_width"
     << f.goal_area_width << "lines" << (f.lines ? 1 : 0);
  write_rgb(fs, "grass", f.grass);
  write_rgb(fs, "line", f.line);
  write_rgb(fs, "floor", f.floor);
  fs << "}";
  fs << "light"
     << "{";
  write_vec(fs, "direction", s.light.direction);
  fs << "ambient" << s.light.ambient;
  write_rgb(fs, "background", s.light.background);
  fs << "}";
  fs << "observer"
     << "{"
     << "x" << s.observer.x << "y" << s.observer.y << "heading" << s.observer.heading << "}";
  fs << "camera_mount"
     << "{"
     << "x" << s.mount.x << "y" << s.mount.y << "height" << s.mount.height << "yaw" << s.mount.yaw << "pitch"
     << s.mount.pitch << "roll" << s.mount.roll << "}";
  fs << "objects"
     << "[";
  for (const Object& o : s.objects) {
    fs << "{"
       << "type" << to_string(o.type);
    if (!o.name.empty()) fs << "name" << o.name;
    write_vec(fs, "centre", o.centre);
    fs << "yaw" << o.yaw;
    write_vec(fs, "size", o.size);
    write_rgb(fs, "colour", o.colour);
    fs << "reflectivity" << o.reflectivity << "}";
  }
  fs << "]";
}

}  // namespace scene_yaml

std::string Scene::to_yaml() const {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  scene_yaml::write_scene(fs, *this);
  return fs.releaseAndGetString();
}

Scene Scene::parse(const std::string& text) {
  cv::FileStorage fs;
  parvis::detail::open_storage_text(fs, text, "sim scene", parvis::detail::StorageSyntax::yaml_only);
  try {
    return scene_yaml::read_scene(fs.root());
  } catch (const parvis::Error&) {
    throw;
  } catch (const std::exception& e) {
    parvis::detail::throw_error(std::string("sim scene: unreadable value (") + e.what() + ")");
  }
}

void Scene::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  parvis::detail::require(out.good(), "sim::Scene::save", "path", "'" + path + "' cannot be written");
  out << to_yaml();
  parvis::detail::require(out.good(), "sim::Scene::save", "path", "'" + path + "': write failed");
}

Scene Scene::load(const std::string& path) {
  const std::string text = parvis::detail::read_file(path, "sim::Scene::load", parvis::detail::max_scene_file_bytes);
  try {
    return parse(text);
  } catch (const parvis::Error& e) {
    throw parvis::Error(std::string(e.what()) + " (in " + path + ")");
  }
}

}  // namespace parvis::sim
