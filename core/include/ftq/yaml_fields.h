// Reading configuration files with errors that point at the line: "file:line: key = value: reason".
// Shared by scenario files (core) and the tuning, verify and study files of the other libraries.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <optional>
#include <map>
#include <string>
#include <vector>

#include "ftq/params.h"

namespace ftq {

/// A rejected configuration file or command-line value. It is a FieldError (a std::invalid_argument):
/// every bad input of ftquad — a file with its line, a flag, a Validate() rule — is one of the two,
/// and `catch (const std::invalid_argument&)` catches them all (exit code 2). what() is the complete
/// message "FILE:LINE: key = value violates rule"; the parts are kept for tests.
class ConfigError : public FieldError {
 public:
  ConfigError(const std::string& where, const std::string& key, const std::string& message)
      : FieldError(key, where + ": " + message), where_(where) {}
  const std::string& where() const { return where_; }  ///< "file:line", "--set key" or "--flag"
  const std::string& key() const { return path(); }    ///< dotted key path

 private:
  std::string where_;
};

/// The document being read: its name, and the keys that came from --set overrides.
struct YamlSource {
  std::string file;
  /// dotted paths set on the command line -> how messages name them ("--set gains.mu", "--samples")
  std::map<std::string, std::string> overridden;
  std::string override_flag = "--set";  ///< the flag of "key=value" overrides (--set, --option, ...)
  /// "file:line" of a node, or "--set path" when the value came from the command line.
  std::string Where(const YAML::Node& node, const std::string& path) const;
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& path,
                         const std::string& message) const;
};

/// Parses a YAML document; a syntax error becomes a ConfigError with the line. Also rejected with
/// the line: bytes that are not UTF-8, a duplicate key (YAML says keys are unique; yaml-cpp would
/// keep the first silently), a second document after "---", nesting deeper than yaml-cpp's limit.
YAML::Node LoadYamlText(const std::string& text, const std::string& file);

/// A command-line flag that sets a file key: `ftquad verify --samples 0` is {"--samples",
/// "samples=0"}, so that a message about it blames --samples, the flag the user typed.
struct FlagValue {
  std::string flag;
  std::string assignment;
};

/// Text of a scalar node, or a short description of a non-scalar one, for messages.
std::string Describe(const YAML::Node& node);

/// What sets the keys of a configuration file besides the file itself.
struct ConfigInputs {
  std::vector<std::string> overrides;   ///< "key.path=value", given with `override_flag`
  std::vector<FlagValue> flags;         ///< dedicated flags turned into assignments (--samples 0)
  std::string override_flag = "--set";  ///< how messages name an override (--set, --option, ...)
};

/// The one way ftquad reads a configuration file — scenario, tuning, study or verify options:
///   ConfigDocument doc(text, file, inputs);        // parse, then overrides and flags on top
///   doc.Read(value, [](auto& r, auto& v) { VisitX(r, v); });  // the field list; unknown keys fail
///   doc.Check([&] { value.Validate(); });           // rules
/// Every error is a ConfigError "FILE:LINE: key = value violates rule" (or "--flag: ..." when the
/// value came from the command line): a FieldError thrown by the rules is placed at the line of
/// its key.
class ConfigDocument {
 public:
  ConfigDocument(const std::string& text, const std::string& file, const ConfigInputs& inputs = {});
  /// Reads the whole document through visit(reader, value) and rejects keys it did not ask for.
  template <class T, class F>
  void Read(T& value, F&& visit) const;
  /// Runs rules(); a FieldError it throws becomes a ConfigError at its key's line (or flag).
  template <class F>
  void Check(F&& rules) const {
    try {
      rules();
    } catch (const ConfigError&) {
      throw;
    } catch (const FieldError& e) {
      Fail(e.path(), e.what());
    }
  }
  /// "file:line" of a dotted key ("parameters.rho11", "algorithm.stages[1]"), the flag that set
  /// it, or the file name when the key is absent.
  std::string Where(const std::string& dotted) const;
  [[noreturn]] void Fail(const std::string& dotted, const std::string& message) const;
  const YAML::Node& root() const { return root_; }

 private:
  YamlSource src_;
  YAML::Node root_;
};

/// The node a dotted path ("gains.rho11", "algorithm.stages[1].name", "parameters.rho11[1]" when
/// that key is written with its brackets) names in a tree, or an
/// undefined node: for pointing a Validate() error (FieldError::path) at its line.
YAML::Node NodeAt(const YAML::Node& root, const std::string& dotted);

/// "file:line" of a dotted key in a configuration file, or "file" when the file cannot be read or
/// lacks the key: for a rule checked after loading (one that involves two files).
std::string WhereInFile(const std::string& file, const std::string& dotted);

/// Whole file as text; throws ConfigError "path: ..." unless it is a regular file (not a directory,
/// a FIFO or a device) of at most kMaxInputBytes (ftq/limits.h) that can be read.
std::string ReadTextFile(const std::string& path);

/// Fails unless the node is a mapping (an absent node is fine).
void RequireMap(const YAML::Node& n, const std::string& path, const YamlSource& src);

/// Field-list visitor that reads a mapping into a struct (see VisitScenario in params.h).
class YamlReader {
 public:
  YamlReader(const YAML::Node& map, std::string prefix, const YamlSource& src);
  void Field(const char* key, double& v);
  void Field(const char* key, Vec3& v);
  void Field(const char* key, bool& v);
  void Field(const char* key, std::string& v);
  void Field(const char* key, long long& v);
  void Field(const char* key, int& v);  ///< a whole number within int's range
  void Field(const char* key, std::uint64_t& v);  ///< a whole number >= 0 (seeds)
  void Field(const char* key, std::optional<double>& v);  ///< a number; absent keeps the value
  /// A mapping of name -> number (cost weights, success bounds): replaces v, in file order.
  void Field(const char* key, std::vector<std::pair<std::string, double>>& v);
  template <class E, size_t N>
  void Enum(const char* key, E& v, const std::array<const char*, N>& names) {
    if (const auto n = Take(key)) v = static_cast<E>(EnumIndex(*n, Path(key), names.data(), N));
  }
  template <class F>
  void Section(const char* key, F&& visit) {
    if (const auto n = Take(key)) ReadMap(*n, Path(key), visit);
  }
  /// A list of mappings, each read by visit(reader, item) into a default T; replaces `items`
  /// when the key is present.
  template <class T, class F>
  void List(const char* key, std::vector<T>& items, F&& visit) {
    const auto n = Take(key);
    if (!n) return;
    RequireList(*n, Path(key));
    items.clear();
    for (size_t i = 0; i < n->size(); ++i) {
      ReadMap((*n)[i], Path(key) + "[" + std::to_string(i) + "]",
              [&](YamlReader& child) { visit(child, items.emplace_back()); });
    }
  }
  /// A mapping of name -> mapping (the free parameters of a tuning file, a study's uncertain
  /// parameters): each entry is a default T with its key in item.*name, read by visit(reader,
  /// item); replaces `items`, in file order.
  template <class T, class F>
  void Entries(const char* key, std::vector<T>& items, std::string T::*name, F&& visit) {
    EachEntry(key, items, [&](const std::string& entry, const YAML::Node& n, const std::string& path) {
      T& item = items.emplace_back();
      item.*name = entry;
      ReadMap(n, path, [&](YamlReader& child) { visit(child, item); });
    });
  }
  /// Whether the mapping has `key` (for rules such as "lower and upper are both given").
  bool Has(const char* key) const { return Child(key).has_value(); }
  /// Rejects keys that no Field/Enum/Section asked for.
  void Finish() const;

 private:
  /// The value under key, or nothing when the key is absent (a present null is an error).
  std::optional<YAML::Node> Child(const char* key) const;
  /// Child(key), and `key` is one the field list asked for.
  std::optional<YAML::Node> Take(const char* key);
  std::string Path(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  /// visit(reader) over the mapping `n` at `path`, which may hold no other keys.
  template <class F>
  void ReadMap(const YAML::Node& n, const std::string& path, F&& visit) const {
    RequireMap(n, path, src_);
    YamlReader child(n, path, src_);
    visit(child);
    child.Finish();
  }
  /// The mapping under `key` (absent: `items` are kept) replaces `items`: add(name, value, path)
  /// for each entry, in file order; an entry without a value is an error.
  template <class Items, class F>
  void EachEntry(const char* key, Items& items, F&& add) {
    const auto n = Take(key);
    if (!n) return;
    RequireMap(*n, Path(key), src_);
    items.clear();
    for (const auto& kv : *n) {
      const std::string path = Path(key) + "." + kv.first.Scalar();
      if (kv.second.IsNull()) src_.Fail(kv.first, path, path + " has no value");
      add(kv.first.Scalar(), kv.second, path);
    }
  }
  /// Index of the scalar `n` in names[0, count), or a ConfigError listing them.
  size_t EnumIndex(const YAML::Node& n, const std::string& path, const char* const* names, size_t count) const;
  void RequireList(const YAML::Node& n, const std::string& path) const;
  YAML::Node map_;
  std::string prefix_;
  const YamlSource& src_;
  std::vector<std::string> keys_;
};

template <class T, class F>
void ConfigDocument::Read(T& value, F&& visit) const {
  YamlReader reader(root_, "", src_);
  visit(reader, value);
  reader.Finish();
}

/// Field-list visitor that writes a struct as YAML.
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}
  /// Numbers, bools and strings as scalars; a Vec3 as a flow list of three.
  template <class T>
  void Field(const char* key, const T& v) { out_ << YAML::Key << key << YAML::Value << v; }
  void Field(const char* key, const Vec3& v);
  template <class E, size_t N>
  void Enum(const char* key, E v, const std::array<const char*, N>& names) {
    out_ << YAML::Key << key << YAML::Value << names[static_cast<size_t>(v)];
  }
  template <class F>
  void Section(const char* key, F&& visit) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    visit(*this);
    out_ << YAML::EndMap;
  }

 private:
  YAML::Emitter& out_;
};

}  // namespace ftq
