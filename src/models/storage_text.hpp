#pragma once
// Opens a YAML (or JSON) text with cv::FileStorage after checking that OpenCV's reader can finish
// on it. OpenCV 4.x's YAML reader never returns on some corrupt texts (docs/robustness.md), so every
// parvis reader of YAML goes through here instead of calling cv::FileStorage::open itself.
#include <string>

#include <opencv2/core/persistence.hpp>

namespace parvis::detail {

enum class StorageSyntax { yaml_only, yaml_or_json };

// Checks `text`, then opens it in `storage`. Everything that goes wrong, including OpenCV's own
// exceptions, becomes parvis::Error starting with "<source>: ".
void open_storage_text(cv::FileStorage& storage, const std::string& text, const std::string& source,
                       StorageSyntax syntax);

// `text` without YAML comments: from a '#' at a line's start or after a space or tab, outside
// quotes, to the line's end, with the blanks before it. Lines and their numbers stay.
std::string strip_yaml_comments(const std::string& text);

// The checks alone (for the tests): throws parvis::Error naming the line and the problem.
void check_storage_text(const std::string& text, const std::string& source, StorageSyntax syntax);

}  // namespace parvis::detail
