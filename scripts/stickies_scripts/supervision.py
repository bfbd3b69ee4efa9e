"""supervisor_t (STICKIES_SUPERVISOR, published at 2 Hz and on every change)
as a time series: plain records, so that the fault decisions can be tested
on streams written by hand.
"""
import collections

from . import lcmlog, lcmtypes

CHANNEL = "STICKIES_SUPERVISOR"
TEMPLATES_CHANNEL = "STICKIES_TEMPLATES"
MODE_CHANNEL = "STICKIES_MODE"

# supervisor_t.state and child_status_t.state (lcmtypes/*.lcm).
RUNNING, SAFE, STOPPING = 0, 1, 2
C_STOPPED, C_STARTING, C_RUNNING, C_STOPPING, C_BACKOFF, C_EXITED = range(6)

# t: publication time (s since the epoch); children: {name: Child}.
Status = collections.namedtuple(
    "Status", "t state reason reinit_state reinit_attempt reinit_request_id reinit_losses children")
# What a loop.lcmlog says of the supervision: the states, whether templates were
# republished for a resume, and when the supervisor requested an initialisation
# (mode_t MODE_INIT publication times, s: one a re-init attempt, sent the moment
# it decides; supervisor_t shows re-init changes only at its next 2 Hz publication).
RunLog = collections.namedtuple("RunLog", "statuses resumed init_requests")
# heartbeat_t: receive time of its last heartbeat (s since the epoch), 0 if none;
# start_t: when its current process was started (s since the epoch), 0 if not running.
Child = collections.namedtuple("Child", "pid state restarts last_exit heartbeat_t start_t", defaults=(0.0,))


def from_message(m):
    """A Status of a decoded stickies.supervisor_t."""
    kids = {c.name: Child(c.pid, c.state, c.restarts, c.last_exit, c.last_heartbeat_utime / 1e6, c.start_utime / 1e6)
            for c in m.children}
    return Status(m.utime / 1e6, m.state, m.reason, m.reinit_state, m.reinit_attempt, m.reinit_request_id,
                  m.reinit_losses, kids)


def read_log(path, types):
    """The RunLog of a loop.lcmlog (statuses in order of publication)."""
    events = lcmlog.read(path, {CHANNEL, TEMPLATES_CHANNEL, MODE_CHANNEL}) or []

    def decoded(channel, cls):
        return [m for _, m in lcmtypes.decode_all([e for e in events if e.channel == channel], cls)]

    statuses = sorted((from_message(m) for m in decoded(CHANNEL, types.supervisor_t)), key=lambda s: s.t)
    resumed = any(m.resume for m in decoded(TEMPLATES_CHANNEL, types.templates_t))
    inits = sorted(m.utime / 1e6 for m in decoded(MODE_CHANNEL, types.mode_t)
                   if m.mode == types.mode_t.MODE_INIT and m.source == "supervisor")
    return RunLog(statuses, resumed, inits)


def tracking(events, types):
    """Whether any supervisor_t of `events` says the loop is tracking (re-init state TRACKING)."""
    return any(m.reinit_state == "TRACKING"
               for _, m in lcmtypes.decode_all([e for e in events if e.channel == CHANNEL], types.supervisor_t))
