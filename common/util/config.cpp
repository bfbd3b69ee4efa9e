#include "util/config.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "util/run_instance.h"

namespace stickies {

std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

namespace {

std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

std::string show(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

template <typename T>
T scalarAs(const YAML::Node& n, const char* what, const Config& c, const std::string& key) {
  if (!n.IsScalar()) throw ConfigError(c.where(key) + ": expected " + what + ", got " + show(n));
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(c.where(key) + ": expected " + what + ", got " + show(n));
  }
}

}  // namespace

Config Config::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

Config Config::load(const std::vector<std::string>& paths) {
  if (paths.empty()) throw ConfigError("<no config>: no file to load");
  Config c;
  for (size_t i = 0; i < paths.size(); ++i) {
    std::ifstream in(paths[i]);
    if (!in) throw ConfigError(paths[i] + ": cannot open the file");
    std::stringstream ss;
    ss << in.rdbuf();
    Config layer = parseLayer(ss.str(), paths[i]);
    if (i == 0)
      c = std::move(layer);
    else
      c.overlay(layer);
  }
  if (c.has(kRunInstanceKey)) c.deriveInstanceKeys();
  return c;
}

Config Config::parseLayer(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(name + ": the top level must be a map of keys");
  return Config(root, name, "", std::make_shared<Origins>());
}

Config Config::parse(const std::string& text, const std::string& name) {
  Config c = parseLayer(text, name);
  if (c.has(kRunInstanceKey)) c.deriveInstanceKeys();
  return c;
}

void Config::overlay(const Config& top) {
  if (!path_.empty() || !top.path_.empty()) throw ConfigError(where("") + ": only a whole config can be layered");
  // Copies of a Config share the YAML tree: this one's layers must not show through them.
  node_ = YAML::Clone(node_);
  origins_ = std::make_shared<Origins>(*origins_);
  mergeMap(node_, top.node_, "", top);
}

void Config::mergeMap(YAML::Node base, const YAML::Node& top, const std::string& path, const Config& from) {
  for (const auto& kv : top) {
    if (!kv.first.IsScalar())
      throw ConfigError(from.file_ + (path.empty() ? "" : ": " + path) + ": a key must be a plain name, got " +
                        show(kv.first));
    const std::string k = kv.first.Scalar();
    const std::string full = path.empty() ? k : path + "." + k;
    const YAML::Node& cbase = base;  // const operator[] does not insert
    const YAML::Node existing = cbase[k];
    if (kv.second.IsMap() && existing.IsDefined() && existing.IsMap()) {
      mergeMap(base[k], kv.second, full, from);
    } else {
      base[k] = YAML::Clone(kv.second);
      setOrigin(full, from.fileOf(full));
    }
  }
}

void Config::setOrigin(const std::string& full_key, const std::string& file) {
  // What was recorded below this key belongs to the value it replaces.
  for (auto it = origins_->lower_bound(full_key); it != origins_->end() && it->first.rfind(full_key, 0) == 0;) {
    const char next = it->first.size() > full_key.size() ? it->first[full_key.size()] : '\0';
    if (next == '\0' || next == '.' || next == '[')
      it = origins_->erase(it);
    else
      ++it;
  }
  (*origins_)[full_key] = file;
}

std::string Config::fullKey(const std::string& key) const {
  return path_.empty() ? key : (key.empty() ? path_ : path_ + "." + key);
}

std::string Config::fileOf(const std::string& key) const {
  if (origins_->empty()) return file_;
  std::string k = fullKey(key);
  while (!k.empty()) {
    const auto it = origins_->find(k);
    if (it != origins_->end()) return it->second;
    const auto cut = k.find_last_of(".[");
    if (cut == std::string::npos) break;
    k.resize(cut);
  }
  return file_;
}

void Config::deriveInstanceKeys() {
  const int instance = get<int>(kRunInstanceKey);
  if (instance < 0 || instance > kMaxRunInstance)
    throw ConfigError(where(kRunInstanceKey) + ": must be in [0, " + std::to_string(kMaxRunInstance) + "], got " +
                      std::to_string(instance));
  const std::vector<InstanceKey>& keys = instanceKeys();
  if (instance_bases_.empty()) {
    for (const InstanceKey& k : keys) {
      const std::string key = k.key;
      const bool section = has(key.substr(0, key.find('.')));
      if (has(key))
        instance_bases_.push_back(get<std::string>(key));
      else
        instance_bases_.push_back(k.needs_section && !section ? "" : k.instance0);
    }
  }
  for (size_t i = 0; i < keys.size(); ++i) {
    const std::string key = keys[i].key;
    const std::string& base = instance_bases_[i];
    if (base.empty() || std::find(overridden_.begin(), overridden_.end(), key) != overridden_.end()) continue;
    if (instance == 0 && !has(key)) continue;  // instance 0 writes nothing the file did not have
    std::string value;
    try {
      value = instanceValue(keys[i], base, instance);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(where(key) + ": " + e.what());
    }
    const auto dot = key.find('.');
    YAML::Node parent;
    parent.reset(node_);
    if (!has(key.substr(0, dot))) parent[key.substr(0, dot)] = YAML::Node(YAML::NodeType::Map);
    YAML::Node sec = parent[key.substr(0, dot)];
    if (!sec.IsMap()) throw ConfigError(where(key.substr(0, dot)) + ": expected a map, got " + show(sec));
    sec[key.substr(dot + 1)] = value;
  }
}

void Config::rejectUnknown(const std::vector<std::string>& known, const std::string& more) const {
  for (const std::string& k : keys()) {
    if (std::find(known.begin(), known.end(), k) != known.end()) continue;
    std::string list;
    for (const std::string& n : known) list += (list.empty() ? "" : ", ") + n;
    throw ConfigError(where(k) + ": unknown key (expected one of: " + list + more + ")");
  }
}

std::string Config::where(const std::string& key) const { return fileOf(key) + ": " + fullKey(key); }

YAML::Node Config::lookup(const std::string& key) const {
  // Note: yaml-cpp's Node::operator= assigns *into* the referenced node;
  // reset() rebinds, which is what walking a path needs.
  YAML::Node cur;
  cur.reset(node_);
  for (const std::string& part : splitKey(key)) {
    if (!cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& ccur = cur;  // const operator[] does not insert
    YAML::Node next = ccur[part];
    if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    cur.reset(next);
  }
  return cur;
}

YAML::Node Config::required(const std::string& key) const {
  YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) throw ConfigError(where(key) + ": missing");
  return n;
}

bool Config::has(const std::string& key) const {
  const YAML::Node n = lookup(key);
  return n.IsDefined() && !n.IsNull();
}

Config Config::section(const std::string& key) const {
  const YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) throw ConfigError(where(key) + ": missing section");
  if (!n.IsMap()) throw ConfigError(where(key) + ": expected a map, got " + show(n));
  return Config(n, file_, fullKey(key), origins_);
}

Config Config::sectionOr(const std::string& key) const {
  if (!has(key)) return Config(YAML::Node(YAML::NodeType::Map), file_, fullKey(key), origins_);
  return section(key);
}

std::vector<Config> Config::list(const std::string& key) const {
  const YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) throw ConfigError(where(key) + ": missing list");
  if (!n.IsSequence()) throw ConfigError(where(key) + ": expected a list, got " + show(n));
  const std::string base = path_.empty() ? key : path_ + "." + key;
  std::vector<Config> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string path = base + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) throw ConfigError(fileOf(key) + ": " + path + ": expected a map, got " + show(n[i]));
    out.push_back(Config(n[i], file_, path, origins_));
  }
  return out;
}

std::vector<std::string> Config::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : node_) {
    // A complex key ("? [a, b]: 1") is not a scalar: as<std::string> threw
    // yaml-cpp's BadConversion, naming no file (tests/fuzz, fuzz.config).
    if (!kv.first.IsScalar())
      throw ConfigError((path_.empty() ? file_ : where("")) + ": a key must be a plain name, got " + show(kv.first));
    out.push_back(kv.first.Scalar());
  }
  return out;
}

void Config::applyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(file_ + ": override '" + assignment + "': expected KEY=VALUE");
  const std::string key = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError(file_ + ": override of " + key + ": " + e.msg);
  }
  const auto parts = splitKey(key);
  for (const auto& p : parts)
    if (p.empty()) throw ConfigError(file_ + ": override '" + assignment + "': empty key component");
  YAML::Node cur;
  cur.reset(node_);  // shares the tree: assignments below write through
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    const YAML::Node& ccur = cur;
    const YAML::Node existing = ccur[parts[i]];
    if (!existing.IsDefined() || existing.IsNull()) cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = cur[parts[i]];
    if (!next.IsMap())
      throw ConfigError(where(key) + ": override goes through " + parts[i] + ", which is not a map");
    cur.reset(next);
  }
  cur[parts.back()] = value;
  setOrigin(fullKey(key), file_);
  // An override of a derived key, or of its section as a whole, wins over run.instance.
  for (const InstanceKey& k : instanceKeys()) {
    const std::string dk = k.key;
    if (dk == key || dk.rfind(key + ".", 0) == 0) overridden_.push_back(dk);
  }
  if (key == kRunInstanceKey || key == "run") {
    if (has(kRunInstanceKey)) deriveInstanceKeys();
  }
}

template <>
bool Config::get<bool>(const std::string& key) const {
  const YAML::Node n = required(key);
  return scalarAs<bool>(n, "true or false", *this, key);
}

template <>
double Config::get<double>(const std::string& key) const {
  const YAML::Node n = required(key);
  const double v = scalarAs<double>(n, "a number", *this, key);
  if (!std::isfinite(v)) throw ConfigError(where(key) + ": expected a finite number, got " + show(n));
  return v;
}

template <>
int64_t Config::get<int64_t>(const std::string& key) const {
  const YAML::Node n = required(key);
  return scalarAs<int64_t>(n, "an integer", *this, key);
}

template <>
int Config::get<int>(const std::string& key) const {
  const int64_t v = get<int64_t>(key);
  if (v < INT32_MIN || v > INT32_MAX) throw ConfigError(where(key) + ": integer out of range");
  return static_cast<int>(v);
}

template <>
std::string Config::get<std::string>(const std::string& key) const {
  const YAML::Node n = required(key);
  return scalarAs<std::string>(n, "a string", *this, key);
}

template <>
std::vector<double> Config::get<std::vector<double>>(const std::string& key) const {
  const YAML::Node n = required(key);
  if (!n.IsSequence()) throw ConfigError(where(key) + ": expected a list of numbers, got " + show(n));
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    const double v = scalarAs<double>(n[i], "a number", *this, k);
    if (!std::isfinite(v)) throw ConfigError(where(k) + ": expected a finite number");
    out.push_back(v);
  }
  return out;
}

template <>
std::vector<int> Config::get<std::vector<int>>(const std::string& key) const {
  const YAML::Node n = required(key);
  if (!n.IsSequence()) throw ConfigError(where(key) + ": expected a list of integers, got " + show(n));
  std::vector<int> out;
  for (size_t i = 0; i < n.size(); ++i) out.push_back(scalarAs<int>(n[i], "an integer", *this, key + "[" + std::to_string(i) + "]"));
  return out;
}

template <>
std::vector<std::string> Config::get<std::vector<std::string>>(const std::string& key) const {
  const YAML::Node n = required(key);
  if (!n.IsSequence()) throw ConfigError(where(key) + ": expected a list of strings, got " + show(n));
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i)
    out.push_back(scalarAs<std::string>(n[i], "a string", *this, key + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace stickies
