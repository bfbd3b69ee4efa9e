#pragma once
// What a recorded run starts (run.out=DIR): two lcm-loggers, one per URL,
// before the services, and stickies-analyze over the log after them.
//   DIR/loop.lcmlog    the control URL
//   DIR/frames.lcmlog  the bulk URL (frames through shared memory leave only
//                      their headers here; inline frames their pixels)
// Pure command construction; services/supervisor/recording.h runs them.
#include <string>
#include <vector>

namespace stickies::supervision {

/// The loggers' URL: `url` with a receive buffer of at least 32 MB (the
/// kernel caps it at net.core.rmem_max), so that the socket holds what
/// arrives while LCM's receive thread is not scheduled. A larger
/// recv_buf_size already in the URL is kept.
std::string loggerUrl(const std::string& url);

struct Command {
  std::string name;
  std::vector<std::string> argv;
};

/// "logger" and "bulk_logger". -m 4000: lcm-logger's default 100 MB of
/// unwritten messages overflows with inline frames on a loaded machine.
std::vector<Command> loggerCommands(const std::string& logger_program, const std::string& control_url,
                                    const std::string& bulk_url, const std::string& out_dir);

/// stickies-analyze over DIR/loop.lcmlog with the run's config and overrides.
Command analyzeCommand(const std::string& bin_dir, const std::string& out_dir, const std::string& config_path,
                       const std::vector<std::string>& sets);

}  // namespace stickies::supervision
