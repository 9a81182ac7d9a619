#pragma once
// The scene format's reading and writing helpers (scene_yaml.cpp), shared with the sequence format
// (sequence_yaml.cpp), which nests a whole scene mapping under its key `scene`. Every reading
// failure throws parvis::Error "sim scene: '<key path>' <problem>"; a caller that nests the
// format rewrites that prefix into its own.
#include <initializer_list>
#include <string>

#include <Eigen/Core>
#include <opencv2/core/persistence.hpp>

#include "parvis/sim/scene.hpp"

namespace parvis::sim::scene_yaml {

[[noreturn]] void fail(const std::string& key, const std::string& problem);
// A map's keys must all be known: a misspelt key would otherwise be silently ignored.
void check_keys(const cv::FileNode& node, const std::string& path, std::initializer_list<const char*> allowed);
// "path.key", or "key" for the root.
std::string join(const std::string& path, const char* key);
// A finite number within the float range.
float read_number(const cv::FileNode& node, const std::string& key);
// Optional keys keep `value` when absent.
void read(const cv::FileNode& map, const std::string& path, const char* key, float& value, bool required);
void read(const cv::FileNode& map, const std::string& path, const char* key, Eigen::Vector3f& value, bool required);
std::string read_string(const cv::FileNode& map, const std::string& path, const char* key, bool required);

// A scene mapping with every key of the format (format, version, ..., objects).
Scene read_scene(const cv::FileNode& root);
// The keys of a scene mapping into the map `fs` has open (the root, or a nested "{").
void write_scene(cv::FileStorage& fs, const Scene& s);

}  // namespace parvis::sim::scene_yaml
