#include "supervision/owner_failover.h"

#include <algorithm>
#include <cstdio>

namespace stickies::supervision {

std::string_view toString(OnOwnerLost p) { return p == OnOwnerLost::kTakeover ? "takeover" : "safe"; }

namespace {
std::string silentFor(const std::string& host, double s) {
  char b[128];
  std::snprintf(b, sizeof b, "host %s lost: no supervisor status for %.1f s", host.c_str(), s);
  return b;
}
}  // namespace

OwnerFailover::OwnerFailover(const FailoverConfig& cfg, std::string self, std::string owner,
                             std::vector<std::string> loop_hosts)
    : cfg_(cfg), self_(std::move(self)), owner_(std::move(owner)), loop_hosts_(std::move(loop_hosts)),
      owns_(self_ == owner_) {}

void OwnerFailover::onStatus(const std::string& host, double time_s, bool claims_owner) {
  if (host == self_) return;
  Heard& h = heard_[host];
  h.last_s = std::max(h.last_s, time_s);
  if (claims_owner) h.last_claim_s = std::max(h.last_claim_s, time_s);
}

FailoverAction OwnerFailover::step(double time_s) {
  using Kind = FailoverAction::Kind;
  if (safe_) return {};
  const auto it = heard_.find(owner_);
  const bool owner_heard = it != heard_.end();
  if (!owns_ && owner_ != self_ && owner_heard && time_s - it->second.last_s >= cfg_.owner_lost_after_s) {
    const std::string why = silentFor(owner_, time_s - it->second.last_s) + ", the re-initialisation owner";
    if (cfg_.on_owner_lost == OnOwnerLost::kSafe) {
      safe_ = true;
      return {Kind::kSafe, why};
    }
    owns_ = true;
    took_over_at_ = time_s;
    return {Kind::kTakeOver, why};
  }
  if (owns_ && tookOver() && owner_heard && it->second.last_claim_s > took_over_at_) {
    owns_ = false;
    took_over_at_ = -1;
    return {Kind::kHandBack, "host " + owner_ + " owns re-initialisation again (the configured owner wins)"};
  }
  if (owns_ && cfg_.host_lost_safe_after_s > 0) {
    for (const std::string& host : loop_hosts_) {
      const auto h = heard_.find(host);
      if (host == self_ || h == heard_.end()) continue;
      if (time_s - h->second.last_s >= cfg_.host_lost_safe_after_s) {
        safe_ = true;
        return {Kind::kSafe, silentFor(host, time_s - h->second.last_s) + ": the loop cannot track without it"};
      }
    }
  }
  return {};
}

}  // namespace stickies::supervision
