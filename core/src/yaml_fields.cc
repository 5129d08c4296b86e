#include "ftq/yaml_fields.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include "ftq/limits.h"

namespace ftq {
namespace {

std::string JoinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

/// Offset of the first byte that does not belong to a well-formed UTF-8 sequence (RFC 3629: no
/// overlong forms, no surrogates, nothing above U+10FFFF), or npos.
size_t InvalidUtf8(std::string_view s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    int n = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // bounds of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    for (int k = 1; k <= n; ++k) {
      if (i + k >= s.size()) return i;
      const auto b = static_cast<unsigned char>(s[i + k]);
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return i;
    }
    i += n + 1;
  }
  return std::string_view::npos;
}

/// Rejects text that is not UTF-8 at `where` (with the line of the bad byte when `with_line`).
void RequireUtf8(const std::string& text, const std::string& where, const std::string& key, bool with_line) {
  const size_t bad = InvalidUtf8(text);
  if (bad == std::string_view::npos) return;
  const long long line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n');
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[bad]));
  throw ConfigError(with_line ? where + ":" + std::to_string(line) : where, key,
                    "byte " + std::string(hex) + " is not UTF-8; text must be valid UTF-8");
}

/// Counts the documents of a YAML stream (the event parser's view) and where the second starts.
struct DocumentCounter : YAML::EventHandler {
  int documents = 0;
  YAML::Mark second = YAML::Mark::null_mark();
  void OnDocumentStart(const YAML::Mark& m) override {
    if (++documents == 2) second = m;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// Rejects a repeated key in any mapping of the tree, at the line of the repetition.
void CheckUniqueKeys(const YAML::Node& node, const std::string& path, const std::string& file) {
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      CheckUniqueKeys(node[i], path + "[" + std::to_string(i) + "]", file);
    }
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> seen;  // key -> 1-based line of its first occurrence
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : Describe(kv.first);
    const std::string full = JoinKey(path, key);
    const int line = kv.first.Mark().line + 1;
    const auto [it, fresh] = seen.emplace(key, line);
    if (!fresh) {
      throw ConfigError(file + ":" + std::to_string(line), full,
                        "duplicate key '" + full + "' (first given at line " +
                            std::to_string(it->second) + "); each key may appear once");
    }
    CheckUniqueKeys(kv.second, full, file);
  }
}

/// Applies "a.b.c=value" to the tree (value parsed as YAML, so lists work: "gains.rho11=[1,2,3]").
/// Records the path in source.overridden; messages about it name `flag` when given (a dedicated
/// flag such as "--samples" that the command turned into this assignment), else
/// "override_flag a.b.c".
void ApplyOverride(YAML::Node& root, const std::string& assignment, YamlSource& source,
                   const std::string& flag) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(flag.empty() ? source.override_flag + " " + assignment : flag, "",
                      "expected key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const std::string where = flag.empty() ? source.override_flag + " " + path : flag;
  RequireUtf8(assignment, where, path, false);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(where, path, "value '" + text + "' is not valid YAML: " + e.msg);
  }
  if (!value || value.IsNull()) value = YAML::Node(text);
  // Walk the dotted path, creating mappings as needed. yaml-cpp nodes are handles: assigning a
  // child handle rebinds, so descend with reset() copies.
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ConfigError(where, path, "empty key in '" + path + "'");
    parts.push_back(p);
  }
  YAML::Node node;
  node.reset(root);
  std::string so_far;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    so_far += (i ? "." : "") + parts[i];
    YAML::Node child = node[parts[i]];
    if (!child.IsDefined() || child.IsNull()) {
      node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child = node[parts[i]];
    } else if (!child.IsMap()) {
      throw ConfigError(where, so_far, so_far + " is not a section");
    }
    YAML::Node next;
    next.reset(child);
    node.reset(next);
  }
  node[parts.back()] = value;
  source.overridden[path] = where;
}

/// A scalar converted by yaml-cpp, or the error `path = value violates path is <what>`.
template <class T>
T ReadScalar(const YAML::Node& n, const std::string& path, const YamlSource& src, const char* what) {
  if (n.IsScalar()) {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
    }
  }
  src.Fail(n, path, Violation(path, Describe(n), path + " is " + what));
}

double ReadDouble(const YAML::Node& n, const std::string& path, const YamlSource& src) {
  return ReadScalar<double>(n, path, src, "a number");
}

std::string ReadString(const YAML::Node& n, const std::string& path, const YamlSource& src) {
  if (!n.IsScalar()) src.Fail(n, path, Violation(path, Describe(n), path + " is a string"));
  return n.Scalar();
}

Vec3 ReadVec3(const YAML::Node& n, const std::string& path, const YamlSource& src) {
  if (n.IsScalar()) {
    const double v = ReadDouble(n, path, src);
    return {v, v, v};
  }
  if (!n.IsSequence() || n.size() != 3) {
    src.Fail(n, path, Violation(path, Describe(n), path + " is a number or a list of 3 numbers"));
  }
  Vec3 out{};
  for (size_t i = 0; i < 3; ++i) {
    out[i] = ReadDouble(n[i], path + "[" + std::to_string(i) + "]", src);
  }
  return out;
}

void CheckKeys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& known,
               const YamlSource& src) {
  if (!map || !map.IsMap()) return;
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string list;
      for (size_t i = 0; i < known.size(); ++i) list += (i ? ", " : "") + known[i];
      const std::string full = JoinKey(path, key);
      src.Fail(kv.first, full, "unknown key '" + full + "' (known here: " + list + ")");
    }
  }
}

/// The key node of `key` in a mapping (its line is the key's even when the value is a block that
/// starts on the next line), or an undefined node.
YAML::Node KeyOf(const YAML::Node& map, const std::string& key) {
  for (const auto& kv : map) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.first;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

/// The walk of NodeAt; `line_node` receives the node that gives the line of the path's last step:
/// a mapping member's key, or a list item.
YAML::Node Walk(const YAML::Node& root, const std::string& dotted, YAML::Node* line_node) {
  YAML::Node node;
  node.reset(root);
  std::stringstream parts(dotted);
  for (std::string part; std::getline(parts, part, '.');) {
    // "stages[1][0]": the key, then one index per bracket; but a key that is itself written with
    // brackets (a tuning file's free parameter "rho11[1]") is that key
    if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const bool literal = static_cast<const YAML::Node&>(node)[part].IsDefined();
    const size_t bracket = literal ? std::string::npos : part.find('[');
    const YAML::Node child = static_cast<const YAML::Node&>(node)[part.substr(0, bracket)];
    if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    if (line_node) line_node->reset(KeyOf(node, part.substr(0, bracket)));
    node.reset(child);
    for (size_t at = bracket; at != std::string::npos; at = part.find('[', at + 1)) {
      const size_t i = std::strtoull(part.c_str() + at + 1, nullptr, 10);
      if (!node.IsSequence() || i >= node.size()) return node;  // the list itself
      const YAML::Node item = static_cast<const YAML::Node&>(node)[i];
      node.reset(item);
      if (line_node) line_node->reset(item);
    }
  }
  return node;
}

/// The node whose line a message about `dotted` names (KeyOf for a mapping member).
YAML::Node LineNodeAt(const YAML::Node& root, const std::string& dotted) {
  YAML::Node line;
  const YAML::Node value = Walk(root, dotted, &line);
  if (!value.IsDefined()) return value;
  return line.IsDefined() && line.Mark().line >= 0 ? line : value;
}

}  // namespace

std::string YamlSource::Where(const YAML::Node& node, const std::string& path) const {
  // An overridden key, or anything below it, came from the command line.
  for (const auto& [o, flag] : overridden) {
    // the override itself, anything below it, or a section it created
    if (path == o || path.rfind(o + ".", 0) == 0 || path.rfind(o + "[", 0) == 0 ||
        o.rfind(path + ".", 0) == 0) {
      return flag;
    }
  }
  if (node && node.Mark().line >= 0) return file + ":" + std::to_string(node.Mark().line + 1);
  return file;
}

void YamlSource::Fail(const YAML::Node& node, const std::string& path,
                      const std::string& message) const {
  throw ConfigError(Where(node, path), path, message);
}

YAML::Node LoadYamlText(const std::string& text, const std::string& file) {
  RequireUtf8(text, file, "", true);
  YAML::Node root;
  DocumentCounter counter;
  try {
    root = YAML::Load(text);
    // Count the documents with the event parser, at most two: YAML::LoadAll loops for ever on a
    // stray ',' at the top level (a fuzzer found it), the bounded count cannot.
    std::stringstream in(text);
    YAML::Parser parser(in);
    for (int k = 0; k < 2 && parser.HandleNextDocument(counter); ++k) {
    }
  } catch (const YAML::DeepRecursion& e) {
    throw ConfigError(file + ":" + std::to_string(e.mark.line + 1), "",
                      "nesting deeper than " + std::to_string(e.depth() - 1) +
                          " levels of lists and mappings: not a configuration file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file + ":" + std::to_string(e.mark.line + 1), "",
                      "YAML syntax error: " + e.msg);
  }
  if (counter.documents > 1) {
    // the line of the "---" that starts the second document: the last marker up to its start
    const long long content = counter.second.line + 1;
    long long line = content, at_line = 1;
    for (size_t i = 0; i < text.size() && at_line <= content; ++at_line) {
      if (text.compare(i, 3, "---") == 0) line = at_line;
      const size_t nl = text.find('\n', i);
      if (nl == std::string::npos) break;
      i = nl + 1;
    }
    throw ConfigError(file + ":" + std::to_string(line), "",
                      "a second YAML document ('---', or text that does not continue the first): "
                      "a configuration file holds one document");
  }
  if (!root || root.IsNull()) return YAML::Node(YAML::NodeType::Map);
  CheckUniqueKeys(root, "", file);
  return root;
}

std::string Describe(const YAML::Node& n) {
  if (!n) return "(nothing)";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  if (n.IsMap()) return "a mapping";
  return "null";
}

void RequireMap(const YAML::Node& n, const std::string& path, const YamlSource& src) {
  if (n && !n.IsNull() && !n.IsMap()) {
    src.Fail(n, path, Violation(path, Describe(n), path + " is a mapping of keys"));
  }
}

YAML::Node NodeAt(const YAML::Node& root, const std::string& dotted) { return Walk(root, dotted, nullptr); }

std::string WhereInFile(const std::string& file, const std::string& dotted) {
  try {
    const YAML::Node node = LineNodeAt(LoadYamlText(ReadTextFile(file), file), dotted);
    if (node.IsDefined() && node.Mark().line >= 0) return file + ":" + std::to_string(node.Mark().line + 1);
  } catch (const std::exception&) {  // the file was read once already; anything now is no line
  }
  return file;
}

std::string ReadTextFile(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw ConfigError(path, "", "cannot open file (no such file)");
  if (std::filesystem::is_directory(status)) throw ConfigError(path, "", "is a directory, not a file");
  if (!std::filesystem::is_regular_file(status)) {
    throw ConfigError(path, "", "is not a regular file (a device, FIFO or socket cannot be read as a file)");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && !WithinLimit(kMaxInputBytes, static_cast<double>(size))) {
    throw ConfigError(path, "", "file size = " + std::to_string(size) + " bytes violates " +
                                    LimitRule(kMaxInputBytes, "size"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(path, "", "read error");
  return ss.str();
}

YamlReader::YamlReader(const YAML::Node& map, std::string prefix, const YamlSource& src)
    : map_(map), prefix_(std::move(prefix)), src_(src) {}

std::optional<YAML::Node> YamlReader::Child(const char* key) const {
  if (!map_.IsDefined() || !map_.IsMap()) return std::nullopt;
  const YAML::Node n = map_[key];
  if (!n.IsDefined()) return std::nullopt;
  if (n.IsNull()) {
    // yaml-cpp marks an empty value at the next line; point at the key instead
    const YAML::Node at = KeyOf(map_, key);
    src_.Fail(at.IsDefined() ? at : n, Path(key), Path(key) + " has no value");
  }
  return n;
}

std::optional<YAML::Node> YamlReader::Take(const char* key) {
  keys_.push_back(key);
  return Child(key);
}

void YamlReader::Field(const char* key, double& v) {
  if (const auto n = Take(key)) v = ReadDouble(*n, Path(key), src_);
}
void YamlReader::Field(const char* key, Vec3& v) {
  if (const auto n = Take(key)) v = ReadVec3(*n, Path(key), src_);
}
void YamlReader::Field(const char* key, bool& v) {
  if (const auto n = Take(key)) v = ReadScalar<bool>(*n, Path(key), src_, "true or false");
}
void YamlReader::Field(const char* key, std::string& v) {
  if (const auto n = Take(key)) v = ReadString(*n, Path(key), src_);
}
void YamlReader::Field(const char* key, long long& v) {
  if (const auto n = Take(key)) v = ReadScalar<long long>(*n, Path(key), src_, "a whole number");
}
void YamlReader::Field(const char* key, int& v) {
  if (const auto n = Take(key)) {
    const long long x = ReadScalar<long long>(*n, Path(key), src_, "a whole number");
    if (x < -2147483647LL || x > 2147483647LL) {
      src_.Fail(*n, Path(key), Violation(Path(key), Describe(*n), Path(key) + " is within the range of int"));
    }
    v = static_cast<int>(x);
  }
}
void YamlReader::Field(const char* key, std::uint64_t& v) {
  if (const auto n = Take(key)) {
    const long long x = ReadScalar<long long>(*n, Path(key), src_, "a whole number");
    if (x < 0) src_.Fail(*n, Path(key), Violation(Path(key), std::to_string(x), Path(key) + " >= 0"));
    v = static_cast<std::uint64_t>(x);
  }
}
void YamlReader::Field(const char* key, std::optional<double>& v) {
  if (const auto n = Take(key)) v = ReadDouble(*n, Path(key), src_);
}
void YamlReader::Field(const char* key, std::vector<std::pair<std::string, double>>& v) {
  EachEntry(key, v, [&](const std::string& name, const YAML::Node& n, const std::string& path) {
    v.emplace_back(name, ReadDouble(n, path, src_));
  });
}
size_t YamlReader::EnumIndex(const YAML::Node& n, const std::string& path, const char* const* names,
                             size_t count) const {
  const std::string s = ReadString(n, path, src_);
  for (size_t i = 0; i < count; ++i) {
    if (s == names[i]) return i;
  }
  std::string list;
  for (size_t i = 0; i < count; ++i) list += (i ? ", " : "") + std::string(names[i]);
  src_.Fail(n, path, Violation(path, "'" + s + "'", path + " is one of " + list));
}
void YamlReader::RequireList(const YAML::Node& n, const std::string& path) const {
  if (!n.IsSequence()) src_.Fail(n, path, Violation(path, Describe(n), path + " is a list"));
}
void YamlReader::Finish() const { CheckKeys(map_, prefix_, keys_, src_); }

ConfigDocument::ConfigDocument(const std::string& text, const std::string& file,
                               const ConfigInputs& inputs)
    : src_{file, {}, inputs.override_flag}, root_(LoadYamlText(text, file)) {
  RequireMap(root_, "", src_);
  for (const auto& o : inputs.overrides) ApplyOverride(root_, o, src_, "");
  for (const auto& f : inputs.flags) ApplyOverride(root_, f.assignment, src_, f.flag);
}

std::string ConfigDocument::Where(const std::string& dotted) const {
  return src_.Where(LineNodeAt(root_, dotted), dotted);
}

void ConfigDocument::Fail(const std::string& dotted, const std::string& message) const {
  src_.Fail(LineNodeAt(root_, dotted), dotted, message);
}

void YamlWriter::Field(const char* key, const Vec3& v) {
  out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << v[0] << v[1] << v[2]
       << YAML::EndSeq;
}

}  // namespace ftq
