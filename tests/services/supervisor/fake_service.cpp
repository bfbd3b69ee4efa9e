// stickies-fake-service: a stand-in child for the supervisor tests
// (tests/services/supervisor). It takes the flags every service takes (--config,
// --set, --name, --log-level), publishes STICKIES_HEARTBEAT on the control
// URL with a progress counter that moves every heartbeat, and misbehaves on
// request:
//   --crash-at-start CODE   exit with CODE at once (a crash loop)
//   --hang-after S          after S seconds stop everything (no heartbeat, no
//                           signal handling: a deadlock inside a handler)
//   --flat                  heartbeats keep coming, progress never moves
//   --ignore-term           SIGTERM and SIGINT are ignored
//   --exit-after S          exit with --exit-code (default 0) after S seconds
//   --hb-period S           heartbeat period (default 0.1 s)
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <spdlog/spdlog.h>

#include "support/clock.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "util/channels.h"

int main(int argc, char** argv) {
  using namespace stickies;
  int crash_code = -1, exit_code = 0;
  double hang_after = -1, exit_after = -1, hb_period = 0.1;
  bool ignore_term = false, flat = false;
  return support::runService(
      "fake_service", argc, argv,
      [&](const support::ServiceContext& ctx) {
        if (crash_code >= 0) {
          spdlog::error("{}: crashing at start (exit {}) as told", ctx.name, crash_code);
          return crash_code;
        }
        if (ignore_term) {
          signal(SIGTERM, SIG_IGN);
          signal(SIGINT, SIG_IGN);
        }
        const Channels ch = parseChannels(ctx.root);
        support::LcmEndpoint lcm(support::parseLcmUrls(ctx.root).control);
        support::Heartbeat hb(lcm, ch.heartbeat, ctx.name, hb_period);
        // A subscription, as every real service has (a warm spare must not make it before promotion).
        int64_t heard = 0;
        lcm.subscribe<heartbeat_t>(ch.heartbeat, [&](const heartbeat_t&, int64_t) { ++heard; });
        const int64_t t0 = support::monoUs();
        int64_t progress = 0, next = 0;
        spdlog::info("{}: pid {} up", ctx.name, getpid());
        while (!ctx.stopRequested()) {
          const double t = (support::monoUs() - t0) / 1e6;
          if (exit_after >= 0 && t >= exit_after) {
            spdlog::info("{}: exiting ({}) after {:.1f} s as told", ctx.name, exit_code, exit_after);
            return exit_code;
          }
          if (hang_after >= 0 && t >= hang_after) {
            spdlog::warn("{}: hanging as told", ctx.name);
            for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
          }
          const int64_t now = support::monoUs();
          if (now >= next) {
            if (!flat) ++progress;
            next = now + static_cast<int64_t>(hb_period * 1e6);
          }
          hb.tick(progress, progress, heartbeat_t::RUNNING);
          lcm.handle(10);
        }
        spdlog::info("{}: stopping ({} heartbeats heard)", ctx.name, heard);
        return 0;
      },
      [&](CLI::App& app) {
        app.add_option("--crash-at-start", crash_code, "exit with this code at once");
        app.add_option("--hang-after", hang_after, "stop heartbeats and signal handling after S seconds");
        app.add_flag("--flat", flat, "heartbeats with a progress that never moves");
        app.add_flag("--ignore-term", ignore_term, "ignore SIGTERM / SIGINT");
        app.add_option("--exit-after", exit_after, "exit after S seconds");
        app.add_option("--exit-code", exit_code, "exit code for --exit-after");
        app.add_option("--hb-period", hb_period, "heartbeat period, seconds");
      });
}
