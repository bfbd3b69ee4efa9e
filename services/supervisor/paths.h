#pragma once
// Where the supervisor finds programs and which configs it accepts.
#include <string>
#include <vector>

namespace stickies::supervisor {

/// The folder of the running executable (the default --bin-dir).
std::string selfDir();
/// The absolute path of a program name searched on PATH (execv does not
/// search); a name with a '/' is returned as is, an unknown one too.
std::string findOnPath(const std::string& name);
/// --allowed-config-dir: the config decides which programs run
/// (services[].argv), so a supervisor started by something else (a launcher,
/// a web UI) can be told to accept only folders an administrator owns.
/// Symbolic links and ".." are resolved first; false with `why` set.
bool configPathAllowed(const std::string& config_path, const std::vector<std::string>& allowed, std::string* why);

}  // namespace stickies::supervisor
