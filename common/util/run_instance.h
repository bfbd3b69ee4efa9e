#pragma once
// run.instance: one integer from which a run's LCM ports and shared-memory
// names are derived, so that several runs on one machine (tests, scripts,
// people) do not hear each other's messages or open each other's rings.
//
//   instance 0   every value as the config file (or the built-in default)
//                has it: today's loop, unchanged
//   instance N   both UDP ports of the LCM URLs move by 2N (control 7667 ->
//                7667 + 2N, bulk 7668 -> 7668 + 2N), and both shm names get
//                the suffix "_iN" (/stickies_frames -> /stickies_frames_iN)
//
// The derivation starts from the file's value of each key (or its built-in
// default when the file has none); a key given with --set keeps its value
// (Config::applyOverride records which keys were set that way). A key whose
// section the config does not have (no rig: in a hardware config) is not
// written.
#include <string>
#include <vector>

namespace stickies {

/// One key that run.instance derives.
struct InstanceKey {
  enum class Kind { LcmUrl, ShmName };
  const char* key;        // dotted config key, e.g. "lcm.url"
  const char* instance0;  // its built-in default: instance 0 when the file has none
  Kind kind;
  bool needs_section;     // written only when the config has the key's section (rig: is the sim's)
};

/// The config key of the instance number.
inline constexpr const char* kRunInstanceKey = "run.instance";
/// Largest instance: the ports stay below 65536 with room (7667 + 2 * 20000).
inline constexpr int kMaxRunInstance = 20000;

/// lcm.url, lcm.bulk_url, transport.ring, rig.camera_ring.
const std::vector<InstanceKey>& instanceKeys();

/// `base` with its port moved by 2 * instance ("udpm://239.255.76.67:7667?ttl=0"
/// -> "...:7669?ttl=0" for 1). Throws std::invalid_argument when `base` has no
/// numeric ":PORT" after its host, or the port leaves 1..65535.
std::string instanceUrl(const std::string& base, int instance);
/// `base` with its port moved by `delta` (any sign); the same errors.
std::string shiftedPortUrl(const std::string& base, long delta);
/// `base` + "_i" + instance; `base` itself for instance 0.
std::string instanceShmName(const std::string& base, int instance);
/// The value of `key` for `instance`, derived from `base`.
std::string instanceValue(const InstanceKey& key, const std::string& base, int instance);

}  // namespace stickies
