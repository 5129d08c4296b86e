#include "ftq/yaml_fields.h"

#include <fstream>
#include <sstream>

namespace ftq {

std::string YamlSource::Where(const YAML::Node& node, const std::string& path) const {
  // An overridden key, or anything below it, came from the command line.
  for (const std::string& o : overridden) {
    // the override itself, anything below it, or a section it created
    if (path == o || path.rfind(o + ".", 0) == 0 || path.rfind(o + "[", 0) == 0 ||
        o.rfind(path + ".", 0) == 0) {
      return override_flag + " " + o;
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
  try {
    YAML::Node root = YAML::Load(text);
    if (!root || root.IsNull()) return YAML::Node(YAML::NodeType::Map);
    return root;
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file + ":" + std::to_string(e.mark.line + 1), "",
                      "YAML syntax error: " + e.msg);
  }
}

YAML::Node LoadYamlFile(const std::string& path) { return LoadYamlText(ReadTextFile(path), path); }

void ApplyOverride(YAML::Node& root, const std::string& assignment, YamlSource& source) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment, "", "expected key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError("--set " + path, path, "value '" + text + "' is not valid YAML: " + e.msg);
  }
  if (!value || value.IsNull()) value = YAML::Node(text);
  // Walk the dotted path, creating mappings as needed. yaml-cpp nodes are handles: assigning a
  // child handle rebinds, so descend with reset() copies.
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ConfigError("--set " + path, path, "empty key in '" + path + "'");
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
      throw ConfigError("--set " + path, so_far, so_far + " is not a section");
    }
    YAML::Node next;
    next.reset(child);
    node.reset(next);
  }
  node[parts.back()] = value;
  source.overridden.insert(path);
}

std::string Describe(const YAML::Node& n) {
  if (!n) return "(nothing)";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  if (n.IsMap()) return "a mapping";
  return "null";
}

double ReadDouble(const YAML::Node& n, const std::string& path, const YamlSource& src) {
  if (n.IsScalar()) {
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
    }
  }
  src.Fail(n, path, path + " = " + Describe(n) + ": expected a number");
}

long long ReadInteger(const YAML::Node& n, const std::string& path, const YamlSource& src) {
  if (n.IsScalar()) {
    try {
      return n.as<long long>();
    } catch (const YAML::Exception&) {
    }
  }
  src.Fail(n, path, path + " = " + Describe(n) + ": expected a whole number");
}

bool ReadBool(const YAML::Node& n, const std::string& path, const YamlSource& src) {
  if (n.IsScalar()) {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
    }
  }
  src.Fail(n, path, path + " = " + Describe(n) + ": expected true or false");
}

std::string ReadString(const YAML::Node& n, const std::string& path, const YamlSource& src) {
  if (!n.IsScalar()) src.Fail(n, path, path + " = " + Describe(n) + ": expected a string");
  return n.Scalar();
}

Vec3 ReadVec3(const YAML::Node& n, const std::string& path, const YamlSource& src) {
  if (n.IsScalar()) {
    const double v = ReadDouble(n, path, src);
    return {v, v, v};
  }
  if (!n.IsSequence() || n.size() != 3) {
    src.Fail(n, path, path + " = " + Describe(n) + ": expected a number or a list of 3 numbers");
  }
  Vec3 out{};
  for (size_t i = 0; i < 3; ++i) {
    out[i] = ReadDouble(n[i], path + "[" + std::to_string(i) + "]", src);
  }
  return out;
}

void RequireMap(const YAML::Node& n, const std::string& path, const YamlSource& src) {
  if (n && !n.IsNull() && !n.IsMap()) {
    src.Fail(n, path, path + " = " + Describe(n) + ": expected a mapping of keys");
  }
}

void CheckKeys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& known,
               const YamlSource& src) {
  if (!map || !map.IsMap()) return;
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    bool found = false;
    for (const auto& k : known) found = found || k == key;
    if (!found) {
      std::string list;
      for (size_t i = 0; i < known.size(); ++i) list += (i ? ", " : "") + known[i];
      const std::string full = path.empty() ? key : path + "." + key;
      src.Fail(kv.first, full, "unknown key '" + full + "' (known here: " + list + ")");
    }
  }
}

std::string JoinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::optional<YAML::Node> ChildOf(const YAML::Node& map, const std::string& key,
                                  const std::string& path, const YamlSource& src) {
  if (!map.IsDefined() || !map.IsMap()) return std::nullopt;
  const YAML::Node n = map[key];
  if (!n.IsDefined()) return std::nullopt;
  if (n.IsNull()) {
    // yaml-cpp marks an empty value at the next line; point at the key instead
    YAML::Node at = n;
    for (const auto& kv : map) {
      if (kv.first.Scalar() == key) at = kv.first;
    }
    src.Fail(at, path, path + " has no value");
  }
  return n;
}

YAML::Node NodeAt(const YAML::Node& root, const std::string& dotted) {
  YAML::Node node;
  node.reset(root);
  size_t start = 0;
  while (start <= dotted.size()) {
    const size_t dot = dotted.find('.', start);
    std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const auto bracket = key.find('[');
    if (bracket != std::string::npos) key = key.substr(0, bracket);
    if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node child = static_cast<const YAML::Node&>(node)[key];
    if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    node.reset(child);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return node;
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

YamlReader::YamlReader(const YAML::Node& map, std::string prefix, const YamlSource& src)
    : map_(map), prefix_(std::move(prefix)), src_(src) {}

std::optional<YAML::Node> YamlReader::Child(const char* key) const {
  return ChildOf(map_, key, Path(key), src_);
}

void YamlReader::Field(const char* key, double& v) {
  keys_.push_back(key);
  if (const auto n = Child(key)) v = ReadDouble(*n, Path(key), src_);
}
void YamlReader::Field(const char* key, Vec3& v) {
  keys_.push_back(key);
  if (const auto n = Child(key)) v = ReadVec3(*n, Path(key), src_);
}
void YamlReader::Field(const char* key, bool& v) {
  keys_.push_back(key);
  if (const auto n = Child(key)) v = ReadBool(*n, Path(key), src_);
}
void YamlReader::Field(const char* key, std::string& v) {
  keys_.push_back(key);
  if (const auto n = Child(key)) v = ReadString(*n, Path(key), src_);
}
void YamlReader::Field(const char* key, long long& v) {
  keys_.push_back(key);
  if (const auto n = Child(key)) v = ReadInteger(*n, Path(key), src_);
}
void YamlReader::Field(const char* key, int& v) {
  keys_.push_back(key);
  if (const auto n = Child(key)) {
    const long long x = ReadInteger(*n, Path(key), src_);
    if (x < -2147483647LL || x > 2147483647LL) {
      src_.Fail(*n, Path(key), Path(key) + " = " + Describe(*n) + ": out of range");
    }
    v = static_cast<int>(x);
  }
}
void YamlReader::Finish() const { CheckKeys(map_, prefix_, keys_, src_); }

void YamlWriter::Field(const char* key, double v) {
  out_ << YAML::Key << key << YAML::Value << v;
}
void YamlWriter::Field(const char* key, const Vec3& v) {
  out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << v[0] << v[1] << v[2]
       << YAML::EndSeq;
}
void YamlWriter::Field(const char* key, long long v) {
  out_ << YAML::Key << key << YAML::Value << v;
}
void YamlWriter::Field(const char* key, int v) {
  out_ << YAML::Key << key << YAML::Value << v;
}
void YamlWriter::Field(const char* key, bool v) {
  out_ << YAML::Key << key << YAML::Value << v;
}
void YamlWriter::Field(const char* key, const std::string& v) {
  out_ << YAML::Key << key << YAML::Value << v;
}

}  // namespace ftq
