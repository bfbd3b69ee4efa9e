#pragma once
// YAML configuration with errors that name the file and the key.
//
//   Config cfg = Config::load("configs/rig.yaml");
//   cfg.applyOverride("rig.camera_fps=750");           // --set
//   const Config cam = cfg.section("camera");
//   double f = cam.get<double>("focal_px");            // required
//   int w = cam.get<int>("width", 640);                // optional, default
//
// Every failure throws ConfigError whose message reads
//   "configs/rig.yaml: camera.focal_px: expected a number, got 'abc'".
//
// Layers (--config A --config B): Config::load({A, B}) reads A, then merges
// B over it: maps merge key by key, anything else (a number, a string, a
// list) in B replaces A's. A message names the file that set the key (B's
// values name B); keys no file set (missing ones) and --set overrides name
// the first file.
// Configuration is read at start-up, so exceptions are fine here; nothing on
// the per-frame path reads a Config.
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace stickies {

/// Numbers in messages as a person wrote them ("0.2", not "0.200000").
std::string formatNumber(double v);

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Config {
 public:
  Config() = default;
  static Config load(const std::string& path);
  /// The files in order, each merged over the ones before (see the top of
  /// this header); run.instance is applied once, to the merged result.
  /// Throws for an empty list.
  static Config load(const std::vector<std::string>& paths);
  static Config parse(const std::string& yaml_text, const std::string& name = "<string>");

  /// "a.b.c=value": value parsed as YAML (number, string, list...). Creates
  /// missing maps. Throws for a malformed override. "run.instance=N"
  /// re-derives the ports and shm names (util/run_instance.h) except those
  /// set by an override, before or after it.
  void applyOverride(const std::string& assignment);

  /// Merges `top` over this root config (maps key by key, other values
  /// replaced). Both must be roots (path() ""). Does not apply run.instance.
  void overlay(const Config& top);

  bool has(const std::string& key) const;
  /// A sub-map; throws when the key is missing or not a map.
  Config section(const std::string& key) const;
  /// A sub-map, or an empty section when the key is missing.
  Config sectionOr(const std::string& key) const;
  std::vector<std::string> keys() const;
  /// The maps of a list ("services: [{...}, {...}]"), each a section whose
  /// messages read "file: key[i].sub". Throws when the key is missing, is
  /// not a list, or an entry is not a map.
  std::vector<Config> list(const std::string& key) const;
  /// Throws ConfigError "file: path.key: unknown key (expected one of: a,
  /// b, ...)" for the first key of this section that is not in `known`;
  /// `more` is appended to the list (", or the shorthands ...").
  void rejectUnknown(const std::vector<std::string>& known, const std::string& more = "") const;

  template <typename T>
  T get(const std::string& key) const;
  template <typename T>
  T get(const std::string& key, const T& fallback) const {
    return has(key) ? get<T>(key) : fallback;
  }

  /// The first (or only) file.
  const std::string& file() const { return file_; }
  /// The file that set `key` of this section (a later layer, or file()),
  /// e.g. to resolve a relative path written in that file.
  std::string fileOf(const std::string& key) const;
  /// Dotted path of this section from the root ("" for the root).
  const std::string& path() const { return path_; }
  /// "file: path.key" for messages.
  std::string where(const std::string& key) const;
  const YAML::Node& node() const { return node_; }

 private:
  using Origins = std::map<std::string, std::string>;  // full dotted key -> file that set it
  Config(YAML::Node n, std::string file, std::string path, std::shared_ptr<Origins> origins)
      : node_(std::move(n)), file_(std::move(file)), path_(std::move(path)), origins_(std::move(origins)) {}
  static Config parseLayer(const std::string& yaml_text, const std::string& name);  // no run.instance
  std::string fullKey(const std::string& key) const;
  void mergeMap(YAML::Node base, const YAML::Node& top, const std::string& path, const Config& from);
  void setOrigin(const std::string& full_key, const std::string& file);
  YAML::Node lookup(const std::string& key) const;    // undefined node when missing
  YAML::Node required(const std::string& key) const;  // throws "file: key: missing"
  /// Writes the keys run.instance derives (util/run_instance.h); root only.
  void deriveInstanceKeys();
  YAML::Node node_{YAML::NodeType::Map};
  std::string file_ = "<config>";
  std::string path_;
  // Keys set by a later layer; a section shares its root's (empty for one file).
  std::shared_ptr<Origins> origins_ = std::make_shared<Origins>();
  // run.instance: the keys set by an override (they keep their value), and
  // each derived key's instance-0 value (file or default; "" = not written)
  // captured at the first derivation, so a second run.instance starts again from it.
  std::vector<std::string> overridden_;
  std::vector<std::string> instance_bases_;
};

// Defined in config.cpp.
template <> bool Config::get<bool>(const std::string&) const;
template <> int Config::get<int>(const std::string&) const;
template <> int64_t Config::get<int64_t>(const std::string&) const;
template <> double Config::get<double>(const std::string&) const;
template <> std::string Config::get<std::string>(const std::string&) const;
template <> std::vector<double> Config::get<std::vector<double>>(const std::string&) const;
template <> std::vector<int> Config::get<std::vector<int>>(const std::string&) const;
template <> std::vector<std::string> Config::get<std::vector<std::string>>(const std::string&) const;

}  // namespace stickies
