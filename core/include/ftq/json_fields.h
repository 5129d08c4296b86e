// Field-list visitor that writes a struct as JSON (see the Visit* functions of params.h).
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ftq {

/// The value, or null where there is none: how every report prints a missing number.
template <class T>
nlohmann::json OrNull(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::json& j) : j_(j) {}
  /// Numbers, bools, strings and Vec3 (as a list of three). The reader's counterpart is
  /// YamlReader (yaml_fields.h): the same Field, Enum, Section and List (a file's named entries are
  /// written as a List).
  template <class T>
  void Field(const char* key, const T& v) { j_[key] = v; }
  /// An absent optional number is null.
  void Field(const char* key, const std::optional<double>& v) { j_[key] = OrNull(v); }
  /// A mapping of name -> number (cost weights, success bounds).
  void Field(const char* key, const std::vector<std::pair<std::string, double>>& v) {
    nlohmann::json m = nlohmann::json::object();
    for (const auto& [name, x] : v) m[name] = x;
    j_[key] = m;
  }
  /// A list of objects, each written by visit(writer, item).
  template <class T, class F>
  void List(const char* key, const std::vector<T>& items, F&& visit) {
    nlohmann::json a = nlohmann::json::array();
    for (const T& item : items) a.push_back(Object([&](JsonWriter& w) { visit(w, item); }));
    j_[key] = a;
  }
  template <class E, std::size_t N>
  void Enum(const char* key, E v, const std::array<const char*, N>& names) {
    j_[key] = names[static_cast<std::size_t>(v)];
  }
  template <class F>
  void Section(const char* key, F&& visit) { j_[key] = Object(visit); }
  /// The object that visit(writer) writes.
  template <class F>
  static nlohmann::json Object(F&& visit) {
    nlohmann::json j = nlohmann::json::object();
    JsonWriter w(j);
    visit(w);
    return j;
  }

 private:
  nlohmann::json& j_;
};

/// A struct as a JSON object through its field list: ToJson(scenario, [](auto& w, const auto& s) {
/// VisitScenario(w, s); }).
template <class T, class F>
nlohmann::json ToJson(const T& value, F&& visit) {
  return JsonWriter::Object([&](JsonWriter& w) { visit(w, value); });
}

}  // namespace ftq
