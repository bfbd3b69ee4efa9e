#pragma once
// Several LCM event logs (one lcm-logger per udpm group, lcm.groups) into
// one, in order of their receive time stamps, so that every reader of
// loop.lcmlog sees one log with every channel, as with a single URL.
// Ties keep the order of `inputs`, then each input's own order; event
// numbers are renumbered from 0. A missing or empty input adds nothing.
#include <string>
#include <vector>

namespace stickies::support {

/// Writes the merge of `inputs` to `output` (which may be one of them: the
/// merge goes to a temporary file renamed over it). False with `err` set
/// when an input cannot be read or the output cannot be written; `output`
/// is then left as it was.
bool mergeEventLogs(const std::vector<std::string>& inputs, const std::string& output, std::string* err);

}  // namespace stickies::support
