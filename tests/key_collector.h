// A field-list visitor that collects every key as "section.key" ("list[].key" inside a List), for
// tests that hold a reference page to the field list it documents.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace ftq::testing {

struct KeyCollector {
  std::vector<std::string> keys;
  std::string prefix;
  template <class X> void Field(const char* k, X&) { keys.push_back(prefix + k); }
  template <class E, size_t N> void Enum(const char* k, E&, const std::array<const char*, N>&) {
    keys.push_back(prefix + k);
  }
  template <class F> void Section(const char* k, F&& f) {
    KeyCollector c;
    c.prefix = prefix + k + ".";
    f(c);
    keys.insert(keys.end(), c.keys.begin(), c.keys.end());
  }
  template <class T, class F> void List(const char* k, std::vector<T>&, F&& f) {
    KeyCollector c;
    c.prefix = prefix + k + "[].";
    T item;
    f(c, item);
    keys.insert(keys.end(), c.keys.begin(), c.keys.end());
  }
};

}  // namespace ftq::testing
