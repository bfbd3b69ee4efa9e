#pragma once
// Failover between the supervisors of a loop on several hosts: what one
// supervisor does when another host goes silent. A host is known by its
// supervisor's status (STICKIES_SUPERVISOR, every 0.5 s and on change);
// `reinit_owner` in it says which supervisor runs re-initialisation.
//
//   this host does not own re-init, the owner host was heard and is silent
//   for owner_lost_after_s:
//     on_owner_lost: safe      -> kSafe
//     on_owner_lost: takeover  -> kTakeOver (this supervisor owns re-init from now)
//   this host took over and the configured owner's status claims ownership
//   again (heard after the takeover)  -> kHandBack (this one stops owning):
//     the configured owner wins, so there is one owner again after one status
//     message; never two for longer than that message's trip
//   this host owns re-init (configured or taken over) and another host of
//   the loop (one that runs services) was heard and is silent for
//   host_lost_safe_after_s (> 0)  -> kSafe: the loop cannot track without
//     that host's services, and a re-initialisation would have failed in
//     that time (the same budget: supervisor.reinit.fail_after_s)
//
// A host never heard is not lost: it has not joined yet (the rig waits for
// the trackers by rig.wait_for). Each action is returned once; after kSafe
// nothing more. Time is seconds on any monotonic clock (the supervisor's);
// nothing here reads a clock or touches LCM.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace stickies::supervision {

enum class OnOwnerLost : uint8_t { kSafe, kTakeover };
std::string_view toString(OnOwnerLost p);

struct FailoverConfig {
  OnOwnerLost on_owner_lost = OnOwnerLost::kSafe;
  double owner_lost_after_s = 1.5;      ///< s of the owner's silence (three status periods) -> lost; > 0
  double host_lost_safe_after_s = 5.0;  ///< s of a loop host's silence before an owner goes SAFE; 0 = never
};

struct FailoverAction {
  enum class Kind : uint8_t { kNone, kTakeOver, kSafe, kHandBack };
  Kind kind = Kind::kNone;
  std::string why;
};

class OwnerFailover {
 public:
  /// `self`: this supervisor's host; `owner`: the configured owner host;
  /// `loop_hosts`: the hosts that run services (self may be among them).
  OwnerFailover(const FailoverConfig& cfg, std::string self, std::string owner, std::vector<std::string> loop_hosts);

  /// A status of another host's supervisor at `time_s`; `claims_owner` = its reinit_owner.
  void onStatus(const std::string& host, double time_s, bool claims_owner);
  /// The decision at `time_s` (non-decreasing across calls).
  FailoverAction step(double time_s);

  bool owns() const { return owns_; }
  bool tookOver() const { return took_over_at_ >= 0; }
  const std::string& owner() const { return owner_; }

 private:
  struct Heard {
    double last_s = -1;
    double last_claim_s = -1;  ///< last status with reinit_owner
  };

  FailoverConfig cfg_;
  std::string self_, owner_;
  std::vector<std::string> loop_hosts_;
  std::map<std::string, Heard> heard_;
  bool owns_, safe_ = false;
  double took_over_at_ = -1;
};

}  // namespace stickies::supervision
