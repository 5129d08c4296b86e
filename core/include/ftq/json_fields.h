// Field-list visitor that writes a struct as JSON (see the Visit* functions of params.h).
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>

namespace ftq {

class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::json& j) : j_(j) {}
  /// Numbers, bools, strings and Vec3 (as a list of three).
  template <class T>
  void Field(const char* key, const T& v) { j_[key] = v; }
  template <class E, std::size_t N>
  void Enum(const char* key, E v, const std::array<const char*, N>& names) {
    j_[key] = names[static_cast<std::size_t>(v)];
  }
  template <class F>
  void Section(const char* key, F&& visit) {
    nlohmann::json child = nlohmann::json::object();
    JsonWriter w(child);
    visit(w);
    j_[key] = child;
  }

 private:
  nlohmann::json& j_;
};

}  // namespace ftq
