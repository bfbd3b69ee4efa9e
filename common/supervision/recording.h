#pragma once
// What a recorded run starts (run.out=DIR): one lcm-logger per URL, before
// the services, and stickies-analyze over the log after them.
//   DIR/loop.lcmlog    the control URL (and, merged in at the end, every
//                      lcm.groups URL: DIR/loop.gK.lcmlog while running)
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

/// lcm-logger's rotation (run.logger_split_mb, run.logger_rotate) for long
/// runs. split_mb 0: one file per URL, as above. split_mb > 0: a new file
/// once one exceeds split_mb MB; rotate N > 0 keeps N files (FILE.0 the
/// newest, lcm-logger --rotate), rotate 0 keeps all (FILE.00, FILE.01, ...,
/// lcm-logger -i). A split log is not one file: stickies-analyze does not
/// run over it at the end.
struct LoggerRotation {
  double split_mb = 0.0;  ///< MB (lcm-logger's, can be fractional); 0 = off
  int rotate = 0;         ///< files kept with split_mb > 0; 0 = all
  bool splits() const { return split_mb > 0.0; }
};

struct Command {
  std::string name;
  std::vector<std::string> argv;
};

/// "logger" and "bulk_logger". -m 4000: lcm-logger's default 100 MB of
/// unwritten messages overflows with inline frames on a loaded machine.
/// Then one "logger_gK" per URL of `group_urls` (lcm.groups, K from 0) into
/// DIR/groupLogName(K), merged into loop.lcmlog when the run ends.
std::vector<Command> loggerCommands(const std::string& logger_program, const std::string& control_url,
                                    const std::string& bulk_url, const std::string& out_dir,
                                    const LoggerRotation& rotation = {},
                                    const std::vector<std::string>& group_urls = {});
/// "loop.gK.lcmlog": the log of the K-th group (from 0).
std::string groupLogName(size_t k);

/// stickies-analyze over DIR/loop.lcmlog with the run's configs (one --config
/// each, in order) and overrides.
Command analyzeCommand(const std::string& bin_dir, const std::string& out_dir, const std::vector<std::string>& config_paths,
                       const std::vector<std::string>& sets);

}  // namespace stickies::supervision
