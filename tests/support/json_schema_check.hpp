#pragma once
// The part of JSON Schema (2020-12) that docs/detections.schema.json uses: type, const, enum,
// required, properties, items, minItems, maxItems, minimum, anyOf, allOf and local $ref. Written for
// the tests so that the schema file and what the demo writes cannot drift apart unnoticed.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace parvis_test {

class JsonSchemaCheck {
 public:
  explicit JsonSchemaCheck(nlohmann::json schema) : root_(std::move(schema)) {}

  // Every place where `value` breaks the schema, as "path: problem"; empty when it conforms.
  std::vector<std::string> problems(const nlohmann::json& value) const {
    std::vector<std::string> out;
    check(root_, value, "$", out);
    return out;
  }

 private:
  const nlohmann::json& resolve(const nlohmann::json& schema) const {
    if (!schema.contains("$ref")) return schema;
    const std::string ref = schema["$ref"];
    const std::string prefix = "#/$defs/";
    if (ref.rfind(prefix, 0) != 0) throw std::runtime_error("unsupported $ref " + ref);
    return root_.at("$defs").at(ref.substr(prefix.size()));
  }

  static bool has_type(const nlohmann::json& v, const std::string& type) {
    if (type == "object") return v.is_object();
    if (type == "array") return v.is_array();
    if (type == "string") return v.is_string();
    if (type == "boolean") return v.is_boolean();
    if (type == "integer") return v.is_number_integer();
    if (type == "number") return v.is_number();
    if (type == "null") return v.is_null();
    throw std::runtime_error("unsupported type " + type);
  }

  void check(const nlohmann::json& raw, const nlohmann::json& v, const std::string& path,
             std::vector<std::string>& out) const {
    const nlohmann::json& s = resolve(raw);
    if (&s != &raw) check_keywords(raw, v, path, out);  // keywords beside a $ref (e.g. description)
    check_keywords(s, v, path, out);
  }

  void check_keywords(const nlohmann::json& s, const nlohmann::json& v, const std::string& path,
                      std::vector<std::string>& out) const {
    if (s.contains("type") && !has_type(v, s["type"])) {
      out.push_back(path + ": not of type " + s["type"].get<std::string>());
      return;
    }
    if (s.contains("const") && v != s["const"]) out.push_back(path + ": not " + s["const"].dump());
    if (s.contains("enum")) {
      bool found = false;
      for (const auto& e : s["enum"]) found = found || e == v;
      if (!found) out.push_back(path + ": " + v.dump() + " not in " + s["enum"].dump());
    }
    if (s.contains("minimum") && v.is_number() && v.get<double>() < s["minimum"].get<double>())
      out.push_back(path + ": below the minimum");
    if (v.is_object()) {
      if (s.contains("required"))
        for (const auto& key : s["required"])
          if (!v.contains(key.get<std::string>())) out.push_back(path + ": lacks " + key.get<std::string>());
      if (s.contains("properties"))
        for (const auto& [key, sub] : s["properties"].items())
          if (v.contains(key)) check(sub, v[key], path + "." + key, out);
    }
    if (v.is_array()) {
      if (s.contains("minItems") && v.size() < s["minItems"].get<std::size_t>())
        out.push_back(path + ": too few items");
      if (s.contains("maxItems") && v.size() > s["maxItems"].get<std::size_t>())
        out.push_back(path + ": too many items");
      if (s.contains("items"))
        for (std::size_t i = 0; i < v.size(); ++i) check(s["items"], v[i], path + "[" + std::to_string(i) + "]", out);
    }
    if (s.contains("allOf"))
      for (const auto& sub : s["allOf"]) check(sub, v, path, out);
    if (s.contains("anyOf")) {
      bool any = false;
      for (const auto& sub : s["anyOf"]) {
        std::vector<std::string> trial;
        check(sub, v, path, trial);
        any = any || trial.empty();
      }
      if (!any) out.push_back(path + ": matches none of anyOf");
    }
  }

  nlohmann::json root_;
};

}  // namespace parvis_test
