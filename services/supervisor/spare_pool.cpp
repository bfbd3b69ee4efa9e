#include "spare_pool.h"

#include <signal.h>

#include <spdlog/spdlog.h>

namespace stickies::supervisor {

SparePool::SparePool(const std::vector<supervision::ServiceSpec>& specs, std::vector<std::vector<std::string>> argvs,
                     supervision::StandbyPolicy policy)
    : specs_(specs), argvs_(std::move(argvs)), policy_(std::move(policy)), spares_(specs.size()) {
  for (const auto& s : specs_) any_ |= policy_.enabled(s.name);
}

void SparePool::step(double now_s, bool any_child_starting) {
  for (size_t i = 0; i < specs_.size(); ++i) {
    const supervision::ServiceSpec& spec = specs_[i];
    std::optional<ChildProcess>& sp = spares_[i];
    if (sp && sp->pid() > 0 && sp->poll()) {
      const supervision::ChildExit exit{sp->exitedCleanly(), sp->exitCode(), sp->exitReason()};
      spdlog::warn("supervisor: {}", policy_.onSpareExit(spec.name, exit, now_s));
      sp.reset();
    }
    const supervision::SpareDecision d = policy_.shouldStart(spec.name, sp && sp->running(), any_child_starting, now_s);
    if (!d.start) continue;
    std::vector<std::string> argv = argvs_[i];
    argv.push_back("--standby");
    sp.emplace(spec.name, std::move(argv));
    sp->setAffinity(spec.cpus);
    sp->setBlockPromotionSignal(true);
    std::string err;
    if (!sp->start(&err)) {
      spdlog::warn("supervisor: {}", policy_.onSpareExit(spec.name, {false, -1, "cannot start: " + err}, now_s));
      sp.reset();
      continue;
    }
    spdlog::info("supervisor: {} spare started (pid {})", spec.name, sp->pid());
  }
}

bool SparePool::promote(size_t i, ChildProcess& into) {
  if (!hasSpare(i)) return false;
  ChildProcess& sp = *spares_[i];
  if (::kill(sp.pid(), SIGUSR1) != 0) return false;  // gone meanwhile: step() reaps it
  into.adopt(sp);
  spares_[i].reset();
  return true;
}

void SparePool::stopAll(double timeout_s) {
  for (auto& sp : spares_)
    if (sp && sp->running()) sp->signalGroup(SIGTERM);
  for (auto& sp : spares_) {
    if (sp) sp->stop(timeout_s);
    sp.reset();
  }
}

}  // namespace stickies::supervisor
