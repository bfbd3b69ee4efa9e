#pragma once
// The time stamps of services on other hosts, moved into one clock: that of
// the host that runs capture (the reference; rig_sim's and capture's
// stamps, exposure times among them, are in it). Each host stamps with its
// own clock; the supervisors estimate the offsets between them
// (clock_offset_t, supervisor/clock_sync.h) and say which service runs
// where (supervisor_t). For each other host H the reference's own estimate
// of H is used, else H's estimate of the reference, negated; a host without
// either keeps its stamps (and is listed as such).
// Moved: input_utime and publish_utime of the surface tracker's, the
// fiducial tracker's and the controller's answers, and the projector's
// forward_utime, each by the offset of its service's host. Stamps copied
// from a frame (exposure_utime) stay in the reference clock already.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "records.h"

namespace stickies::analyze {

struct ClockAlignment {
  std::string reference_host;              ///< capture's host; "" when unknown (nothing moved)
  std::map<std::string, int64_t> shift_us;  ///< host -> us added to its stamps
  std::map<std::string, int64_t> error_bound_us;  ///< host -> the estimate's error bound
  std::vector<std::string> unknown_hosts;  ///< other hosts without an estimate: not moved
};

/// Moves the stamps of `r` (see above) and says by how much.
ClockAlignment alignClocks(RunRecords& r);

}  // namespace stickies::analyze
