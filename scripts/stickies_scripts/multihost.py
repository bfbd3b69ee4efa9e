"""The loop on two hosts joined only by a network: three network namespaces
("rig", "vision", "recorder") on one bridge, each process with its own
/dev/shm mount, one supervisor per host running configs/two_hosts.yaml and
lcm-logger in the third namespace. Then stickies-analyze on the recorder's
log, with the publish counts of both hosts, and bounds on the report.

Needs root (ip netns, mount). The namespaces are named stkmh<PID>-<role>;
they, the bridge and the veth pairs (which live only inside them) are
removed at the end, on failure too, and the ones a killed earlier run left
(whose PID is gone) at the next start.
"""
import json
import os
import re
import shutil
import signal
import subprocess
import time

from . import lcmlog, lcmtypes

PREFIX = "stkmh"
SUBNET = "10.200.76"  # only inside the namespaces this module creates
ROLES = {"rig": 1, "vision": 2, "recorder": 3}
MCAST = "224.0.0.0/4"


def _ip(*args, check=True):
    r = subprocess.run(["ip", *args], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise RuntimeError(f"ip {' '.join(args)}: {r.stderr.strip()}")
    return r


def stale_namespaces(names, alive):
    """The names of `names` made by a run of this module whose process is not `alive(pid)`."""
    out = []
    for n in names:
        m = re.fullmatch(PREFIX + r"(\d+)-\w+", n)
        if m and not alive(int(m.group(1))):
            out.append(n)
    return out


def _pid_alive(pid):
    return os.path.exists(f"/proc/{pid}")


def _netns_names():
    r = _ip("netns", "list", check=False)
    return [line.split()[0] for line in r.stdout.splitlines() if line.strip()]


class Network:
    """rig, vision and recorder namespaces on one bridge (in the recorder's namespace, multicast snooping off)."""

    def __init__(self):
        self.ns = {role: f"{PREFIX}{os.getpid()}-{role}" for role in ROLES}
        self.created = []

    def up(self):
        for n in stale_namespaces(_netns_names(), _pid_alive):
            _ip("netns", "del", n, check=False)
        for role, name in self.ns.items():
            _ip("netns", "add", name)
            self.created.append(name)
            _ip("-n", name, "link", "set", "lo", "up")
        rec = self.ns["recorder"]
        _ip("-n", rec, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0")
        _ip("-n", rec, "link", "set", "br0", "up")
        for role in ("rig", "vision"):
            port = f"p{role}"
            # Both ends are created inside namespaces of this run: no name in the caller's namespace.
            _ip("-n", rec, "link", "add", port, "type", "veth", "peer", "name", "eth0", "netns", self.ns[role])
            _ip("-n", rec, "link", "set", port, "master", "br0", "up")
            self._address(role, "eth0")
        self._address("recorder", "br0")

    def _address(self, role, dev):
        name = self.ns[role]
        _ip("-n", name, "addr", "add", f"{SUBNET}.{ROLES[role]}/24", "dev", dev)
        _ip("-n", name, "link", "set", dev, "up", "multicast", "on")
        _ip("-n", name, "route", "add", MCAST, "dev", dev)

    def set_link(self, role, up):
        """Cuts (`up` False) or restores `role`'s link: its port on the bridge goes down or up. The host's
        own eth0 stays up with its address and routes (it sees no carrier), as a pulled cable would leave it."""
        _ip("-n", self.ns["recorder"], "link", "set", f"p{role}", "up" if up else "down")

    def down(self):
        for name in self.created:
            _ip("netns", "del", name, check=False)
        self.created = []

    def argv(self, role, cmd):
        """`cmd` inside `role`'s namespace with a /dev/shm of its own."""
        return ["ip", "netns", "exec", self.ns[role], "unshare", "--mount", "--propagation", "private", "sh", "-c",
                'mount -t tmpfs -o size=1g tmpfs /dev/shm && exec "$@"', "multihost", *cmd]


class Processes:
    """Started in sessions of their own, stopped by process group."""

    def __init__(self):
        self.procs = []

    def start(self, argv, log_path, env=None):
        log = open(log_path, "w")
        p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                             env={**os.environ, **(env or {})})
        log.close()
        self.procs.append(p)
        return p

    @staticmethod
    def stop(p, sig=signal.SIGTERM, timeout=10.0):
        if p.poll() is None:
            try:
                os.killpg(p.pid, sig)
            except ProcessLookupError:
                pass
            try:
                p.wait(timeout)
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.wait()

    def stop_all(self):
        for p in reversed(self.procs):
            self.stop(p)
        self.procs = []


def read_report(path):
    with open(path) as f:
        return json.load(f)


def check_report(r, bounds):
    """The failures of report `r` against `bounds` (a dict; a bound that is None is not checked), as sentences."""
    fails = []
    a = r.get("alignment_rms_px") or {}
    log = r.get("log") or {}
    if (r.get("frames") or 0) < bounds["min_frames"]:
        fails.append(f"{r.get('frames')} frames, expected at least {bounds['min_frames']}")
    for q in ("p50", "p95"):
        v, b = a.get(q), bounds.get(f"max_alignment_{q}_px")
        if b is not None and (v is None or v > b):
            fails.append(f"alignment {q} {v} px above {b}")
    frames = max(1, r.get("frames") or 0)
    for k in ("dropped_frames", "lost_frames"):
        frac, b = (r.get(k) or 0) / frames, bounds.get(f"max_{k}_fraction")
        if b is not None and frac > b:
            fails.append(f"{k} {r.get(k)} of {frames} ({frac:.1%}) above {b:.1%}")
    missing = log.get("records_missing_total")
    if missing is None:
        fails.append("log completeness not known (no publish counts)")
    elif missing != 0:
        lost = {k: v for k, v in (log.get("records_missing") or {}).items() if v}
        fails.append(f"the recorder's log misses {missing} records: {lost}")
    restarted = [f"{h}: {n}" for h, names in (r.get("multihost_restarts") or {}).items() for n in names]
    if restarted and bounds.get("no_restarts"):
        fails.append(f"children restarted: {', '.join(restarted)}")
    pub = log.get("publish_counts") or {}
    for ch in bounds["channels_published"]:
        if not pub.get(ch):
            fails.append(f"no publish count for {ch}: that host's messages were not counted")
    fails += check_clocks(r, bounds.get("vision_clock_offset_ms"), bounds.get("cross_host_latencies", True))
    return fails


# Cross-host latencies that the clock offset would make absurd: the answer
# of the other host must come after the message it answers, and soon.
CROSS_HOST_LATENCIES = ("surface_in", "controller_in")
MAX_CROSS_HOST_P50_MS = 50.0


def check_clocks(r, injected_ms, latencies=True):
    """With `injected_ms` added to the vision host's clock: the analysis found it (within the
    estimate's error bound plus 1 ms) and (`latencies`) the cross-host latencies are in one clock."""
    if injected_ms is None:
        return []
    fails = []
    clocks = r.get("clocks") or {}
    shift = (clocks.get("shift_ms") or {}).get("vision")
    bound = (clocks.get("error_bound_ms") or {}).get("vision") or 0.0
    if shift is None:
        fails.append(f"no clock offset for host vision (clocks: {clocks})")
    elif abs(shift + injected_ms) > bound + 1.0:
        fails.append(f"vision's clock moved by {shift} ms, expected {-injected_ms} +- {bound + 1.0} ms")
    lat = r.get("latency_ms") or {}
    for k in CROSS_HOST_LATENCIES if latencies else ():
        p50 = (lat.get(k) or {}).get("p50")
        if p50 is None or not 0.0 <= p50 <= MAX_CROSS_HOST_P50_MS:
            fails.append(f"latency {k} p50 {p50} ms outside [0, {MAX_CROSS_HOST_P50_MS}]: two clocks mixed")
    return fails


def restarts(log_path):
    """The children a supervisor restarted, from its log ("supervisor: restarted NAME (pid ...")."""
    try:
        with open(log_path, errors="replace") as f:
            return re.findall(r"supervisor: restarted (\S+) \(pid", f.read())
    except OSError:
        return []


def summary(r):
    a, lat = r.get("alignment_rms_px") or {}, (r.get("latency_ms") or {}).get("capture_to_command") or {}
    return (f"{r.get('frames')} frames, {r.get('dropped_frames')} dropped, {r.get('lost_frames')} lost, "
            f"alignment p50 {a.get('p50')} p95 {a.get('p95')} px, capture-to-command p50 {lat.get('p50')} ms, "
            f"log records missing {(r.get('log') or {}).get('records_missing_total')}")


def find_queue_module(bin_dir):
    for m in (os.path.join(bin_dir, "..", "lib", "libstickies-lcm-queue.so"),):
        if os.path.isfile(m):
            return os.path.realpath(m)
    return None


def config_urls(bin_dir, config, sets):
    """lcm.url and lcm.bulk_url as the services resolve them."""
    argv = [os.path.join(bin_dir, "stickies-config"), "--config", config]
    for s in sets:
        argv += ["--set", s]
    r = subprocess.run(argv + ["lcm.url", "lcm.bulk_url"], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"stickies-config: {r.stderr.strip()}")
    return r.stdout.split()


def logger_url(url):
    """The URL with a receive buffer of at least 32 MB (what the supervisor gives its loggers)."""
    key = "recv_buf_size="
    if key in url:
        return re.sub(key + r"\d+", lambda m: key + str(max(int(m.group(0)[len(key):]), 32 << 20)), url)
    return url + ("&" if "?" in url else "?") + key + str(32 << 20)


def run_mode(net, bin_dir, config, out, sets, duration_s, timeout_s, vision_clock_offset_ms=0.0):
    """One run of both hosts into `out`; the report (dict) and the supervisors' exit codes.
    `vision_clock_offset_ms` is added to every time stamp of the vision host (STICKIES_CLOCK_OFFSET_US)."""
    shutil.rmtree(out, ignore_errors=True)
    counts = os.path.join(out, "publish_counts")
    rec = os.path.join(out, "recorder")
    os.makedirs(counts)
    os.makedirs(rec)
    sets = list(sets) + [f"lcm.publish_counts_dir={counts}", f"run.duration_s={duration_s}"]
    url, bulk = config_urls(bin_dir, config, sets)
    procs = Processes()
    module = find_queue_module(bin_dir)
    env = {"LD_PRELOAD": module, "STICKIES_LCM_QUEUE_CAPACITY": "65536"} if module else {}
    try:
        for name, u, f in (("logger", url, "loop.lcmlog"), ("bulk_logger", bulk, "frames.lcmlog")):
            procs.start(net.argv("recorder", ["lcm-logger", f"--lcm-url={logger_url(u)}", "-f", "-q", "-m", "4000",
                                              os.path.join(rec, f)]),
                        os.path.join(out, f"{name}.log"), env)
        time.sleep(0.5)  # the loggers subscribed before anyone publishes
        sup = [os.path.join(bin_dir, "stickies-supervisor"), "--config", config, "--no-analyze"]
        for s in sets:
            sup += ["--set", s]
        vision_env = {"STICKIES_CLOCK_OFFSET_US": str(int(round(vision_clock_offset_ms * 1000)))}
        vision = procs.start(net.argv("vision", sup + ["--host", "vision"]), os.path.join(out, "vision.log"), vision_env)
        rig = procs.start(net.argv("rig", sup + ["--host", "rig"]), os.path.join(out, "rig.log"))
        try:
            rig_rc = rig.wait(timeout_s)
        except subprocess.TimeoutExpired:
            rig_rc = None
            Processes.stop(rig)
        vision_rc = vision.poll()
        Processes.stop(vision)  # the vision host has no main service: it runs until stopped
        time.sleep(0.5)  # the last messages still in flight or queued in the loggers
        for p in procs.procs[:2]:
            Processes.stop(p, signal.SIGINT)
    finally:
        procs.stop_all()
    if rig_rc != 0:
        return None, f"rig supervisor exit {rig_rc} (None = timed out); see {out}/rig.log"
    if vision_rc is not None:
        return None, f"vision supervisor exited early ({vision_rc}); see {out}/vision.log"
    an = [os.path.join(bin_dir, "stickies-analyze"), os.path.join(rec, "loop.lcmlog"), "--config", config,
          "--out", out, "--no-plot", "--publish-counts", counts]
    for s in sets:
        an += ["--set", s]
    with open(os.path.join(out, "analyze.log"), "w") as log:
        r = subprocess.run(an, stdout=log, stderr=subprocess.STDOUT, timeout=300)
    if r.returncode != 0:
        return None, f"stickies-analyze exit {r.returncode}; see {out}/analyze.log"
    report = read_report(os.path.join(out, "report.json"))
    # Which children either supervisor restarted: a healthy run restarts none.
    report["multihost_restarts"] = {h: restarts(os.path.join(out, f"{h}.log")) for h in ("rig", "vision")}
    return report, None


# Failover: one host dies (every process of its namespace SIGKILLed) while
# the other runs on. The supervisors' and services' log lines carry wall
# time to the ms ("[HH:MM:SS.mmm]"), the same clock as the kill's.
LOG_TIME = re.compile(r"^\[(\d\d):(\d\d):(\d\d)\.(\d\d\d)\]")


def log_lines(path):
    """(seconds since midnight, line) of every stamped line of a log."""
    out = []
    try:
        with open(path, errors="replace") as f:
            for line in f:
                m = LOG_TIME.match(line)
                if m:
                    h, mi, s, ms = (int(g) for g in m.groups())
                    out.append((h * 3600 + mi * 60 + s + ms / 1000.0, line.rstrip("\n")))
    except OSError:
        pass
    return out


def seconds_of_day(t):
    lt = time.localtime(t)
    return lt.tm_hour * 3600 + lt.tm_min * 60 + lt.tm_sec + (t % 1.0)


def first_after(lines, t, pattern):
    """The first (time, line) at or after `t` (seconds of day) whose line matches `pattern`, else None."""
    rx = re.compile(pattern)
    for ts, line in lines:
        if ts >= t - 0.0005 and rx.search(line):
            return ts, line
    return None


def wait_for_line(path, pattern, timeout_s, proc=None):
    rx = re.compile(pattern)
    t_end = time.time() + timeout_s
    while time.time() < t_end:
        if any(rx.search(line) for _, line in log_lines(path)):
            return True
        if proc is not None and proc.poll() is not None:
            return False
        time.sleep(0.05)
    return False


def kill_namespace(ns):
    """SIGKILL every process in network namespace `ns` (this run's): the host dies at once."""
    r = _ip("netns", "pids", ns, check=False)
    pids = [int(p) for p in r.stdout.split()]
    for pid in pids:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return pids


def check_failover(case, kill_t, lines, rig_rc, status_text, bounds):
    """The failures of one failover case, as sentences. `kill_t`: seconds of day of the kill."""
    fails = []
    if rig_rc != 3:
        fails.append(f"rig supervisor exit {rig_rc}, expected 3 (SAFE)")
    safe = first_after(lines, kill_t, r"supervisor: SAFE: ")
    if safe is None:
        fails.append("no 'supervisor: SAFE' line after the kill")
    else:
        dt = safe[0] - kill_t
        lo, hi = bounds["safe_after_s"]
        if not lo <= dt <= hi:
            fails.append(f"SAFE {dt:.3f} s after the kill, expected in [{lo}, {hi}] s")
        if bounds["safe_reason"] not in safe[1]:
            fails.append(f"SAFE for another reason: {safe[1]}")
    if case == "vision_dies":
        tracked = [ts for ts, line in lines if "supervisor: first tracked frame" in line and ts <= kill_t]
        reinit = tracked and first_after(lines, tracked[-1], r"supervisor: re-init attempt")
        if reinit and reinit[0] <= kill_t:
            fails.append("inconclusive: the loop lost tracking before the kill (the projector was re-initialising)")
        blank = first_after(lines, kill_t, r"projector: no command for .* content blanked")
        if blank is None:
            fails.append("the projector's watchdog did not blank after the kill")
        elif blank[0] - kill_t > bounds["max_blank_s"]:
            fails.append(f"projector blanked {1e3 * (blank[0] - kill_t):.0f} ms after the kill, "
                         f"bound {1e3 * bounds['max_blank_s']:.0f} ms")
    if case == "owner_dies_takeover":
        took = first_after(lines, kill_t, r"supervisor: takes over re-initialisation: host vision lost")
        if took is None:
            fails.append("the rig supervisor did not take over re-initialisation")
        else:
            lo, hi = bounds["takeover_after_s"]
            if not lo <= took[0] - kill_t <= hi:
                fails.append(f"took over {took[0] - kill_t:.3f} s after the kill, expected in [{lo}, {hi}] s")
        if not re.search(r"supervisor host rig .*\n  re-init: .*taken over \(host vision lost", status_text or ""):
            fails.append(f"the rig supervisor's status does not say it took over: {status_text!r}")
    return fails


def _status(net, bin_dir, config, sets, out):
    """`stickies-supervisor --status` from the recorder's namespace (every host's supervisor), also into status.txt."""
    st = subprocess.run(net.argv("recorder", [os.path.join(bin_dir, "stickies-supervisor"), "--status", "--config", config]
                                 + [a for s in sets for a in ("--set", s)]), capture_output=True, text=True, timeout=30)
    with open(os.path.join(out, "status.txt"), "w") as f:
        f.write(st.stdout + st.stderr)
    return st.stdout


def check_handback(kill_wall, lines, status_text, bounds):
    """owner_returns: taken over after the kill, handed back after the owner's return, one owner (vision) in the status."""
    kill_t = seconds_of_day(kill_wall)
    fails = []
    took = first_after(lines, kill_t, r"supervisor: takes over re-initialisation")
    back = first_after(lines, kill_t, r"supervisor: hands re-initialisation back")
    if took is None:
        fails.append("the rig supervisor did not take over")
    if back is None or (took is not None and back[0] < took[0]):
        fails.append("the rig supervisor did not hand re-initialisation back when the vision host returned")
    owners = re.findall(r"supervisor host (\S+) pid \d+: \S+.*\n  re-init:", status_text or "")
    if owners != ["vision"]:
        fails.append(f"owners in the status after the hand-back: {owners}, expected ['vision']: {status_text!r}")
    return fails


def run_failover(net, bin_dir, config, out, sets, case, bounds, timeout_s):
    """Both hosts, then the vision host killed (after the rig tracked, or heard it); the
    rig supervisor must end SAFE as `bounds` say. Returns (facts dict, failures list)."""
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    procs = Processes()
    rig_log, status_text = os.path.join(out, "rig.log"), None
    try:
        sup = [os.path.join(bin_dir, "stickies-supervisor"), "--config", config, "--no-analyze"]
        for s in sets:
            sup += ["--set", s]
        procs.start(net.argv("vision", sup + ["--host", "vision"]), os.path.join(out, "vision.log"))
        rig = procs.start(net.argv("rig", sup + ["--host", "rig"]), rig_log)
        # vision_dies: the rig owns and tracked (the projector shows content);
        # owner_dies_*: the rig heard the vision host (a clock exchange, then settle_s: two status periods).
        ready = r"supervisor: first tracked frame" if case == "vision_dies" else r"supervisor: clock of host vision"
        if not wait_for_line(rig_log, ready, bounds["ready_timeout_s"], rig):
            return {}, [f"not ready ('{ready}' in rig.log) within {bounds['ready_timeout_s']} s; see {rig_log}"]
        time.sleep(bounds.get("settle_s", 0.0))
        kill_wall = time.time()
        killed = kill_namespace(net.ns["vision"])
        if case == "owner_returns":
            # Taken over, then the vision host comes back: the rig must hand back; one owner in the status.
            if wait_for_line(rig_log, r"supervisor: takes over", 10.0, rig):
                procs.start(net.argv("vision", sup + ["--host", "vision"]), os.path.join(out, "vision_again.log"))
                if wait_for_line(rig_log, r"supervisor: hands re-initialisation back", 20.0, rig):
                    time.sleep(0.6)  # one more status period of both
                    status_text = _status(net, bin_dir, config, sets, out)
            lines = log_lines(rig_log)
            procs.stop_all()
            return {"killed_pids": len(killed)}, check_handback(kill_wall, lines, status_text, bounds)
        if case == "owner_dies_takeover" and wait_for_line(rig_log, r"supervisor: takes over", 10.0, rig):
            status_text = _status(net, bin_dir, config, sets, out)
        try:
            rig_rc = rig.wait(timeout_s)
        except subprocess.TimeoutExpired:
            rig_rc = None
    finally:
        procs.stop_all()
    kill_t = seconds_of_day(kill_wall)
    lines = log_lines(rig_log)
    facts = {"killed_pids": len(killed), "rig_rc": rig_rc}
    for key, pattern in (("blank", r"projector: no command for .* content blanked"), ("safe", r"supervisor: SAFE: "),
                         ("takeover", r"supervisor: takes over")):
        hit = first_after(lines, kill_t, pattern)
        facts[f"{key}_after_ms"] = None if hit is None else round(1e3 * (hit[0] - kill_t), 1)
    if not killed:
        return facts, ["no process found in the vision namespace to kill"]
    return facts, check_failover(case, kill_t, lines, rig_rc, status_text, bounds)


# A network split: the vision host's link cut while both hosts run on, then
# (split_heals) restored. Times are from the cut; a host's silence counts
# from the last status the other heard, up to 0.5 s before the cut.
SAFE_LINE = r"supervisor: SAFE: "


def _after(lines, t, pattern):
    hit = first_after(lines, t, pattern)
    return None if hit is None else round(hit[0] - t, 3)


def check_split(case, cut_t, heal_t, rig, vision, rcs, status_text, tracked_after_heal, bounds):
    """The failures of one split case, as sentences. `rig`, `vision`: each host's stamped log lines;
    `rcs`: (rig, vision) exit codes (None: still running when the case ended); `tracked_after_heal`: surface
    answers TRACKED that the recorder received after the link came back; times in seconds of day."""
    fails = []

    def within(what, dt, key):
        lo, hi = bounds[key]
        if dt is None:
            fails.append(f"no {what} after the cut")
        elif not lo <= dt <= hi:
            fails.append(f"{what} {dt:.3f} s after the cut, expected in [{lo}, {hi}] s")

    if case in ("split_safe", "split_blank"):
        # Each side decides alone: the vision host has lost its owner, the rig (the owner) its trackers' host.
        for name, lines, rc, reason, key in (("vision", vision, rcs[1], "the re-initialisation owner", "vision_safe_after_s"),
                                             ("rig", rig, rcs[0], "host vision lost", "rig_safe_after_s")):
            safe = first_after(lines, cut_t, SAFE_LINE)
            within(f"{name} SAFE", None if safe is None else safe[0] - cut_t, key)
            if safe is not None and reason not in safe[1]:
                fails.append(f"{name} SAFE for another reason: {safe[1]}")
            if rc != 3:
                fails.append(f"{name} supervisor exit {rc}, expected 3 (SAFE)")
    if case == "split_blank":
        blank = _after(rig, cut_t, r"projector: no command for .* content blanked")
        if blank is None:
            fails.append("the projector's watchdog did not blank after the cut")
        elif blank > bounds["max_blank_s"]:
            fails.append(f"projector blanked {1e3 * blank:.0f} ms after the cut, bound {1e3 * bounds['max_blank_s']:.0f} ms")
    if case == "split_heals":
        took = first_after(vision, cut_t, r"supervisor: takes over re-initialisation: host rig lost")
        within("vision takeover", None if took is None else took[0] - cut_t, "takeover_after_s")
        for name, lines in (("rig", rig), ("vision", vision)):
            if first_after(lines, cut_t, SAFE_LINE):
                fails.append(f"{name} went SAFE during the split (fail_after_s=0 keeps both running)")
        if heal_t is None:
            fails.append("the link was not restored (no takeover to wait for)")
            return fails
        back = _after(vision, heal_t, r"supervisor: hands re-initialisation back")
        if back is None or back > bounds["handback_within_s"]:
            fails.append(f"vision handed re-initialisation back {back} s after the link came back, "
                         f"expected within {bounds['handback_within_s']} s")
        if tracked_after_heal < bounds["min_tracked_after_heal"]:
            fails.append(f"{tracked_after_heal} surface answers TRACKED in the recorder's log after the link came back, "
                         f"expected at least {bounds['min_tracked_after_heal']}: the loop did not track again")
        owners = re.findall(r"supervisor host (\S+) pid \d+: \S+.*\n  re-init:", status_text or "")
        if owners != ["rig"]:
            fails.append(f"owners in the status after the link came back: {owners}, expected ['rig']: {status_text!r}")
    return fails


def run_split(net, bin_dir, config, out, sets, case, bounds, timeout_s):
    """Both hosts track, then the vision host's link is cut (and, split_heals, restored after the takeover).
    Returns (facts dict, failures list)."""
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    procs = Processes()
    rig_log, vision_log = os.path.join(out, "rig.log"), os.path.join(out, "vision.log")
    loop_log = os.path.join(out, "loop.lcmlog")  # the control URL, recorded from the third namespace
    status_text, heal_wall, rcs = None, None, (None, None)
    try:
        sup = [os.path.join(bin_dir, "stickies-supervisor"), "--config", config, "--no-analyze"]
        for s in sets:
            sup += ["--set", s]
        url, _ = config_urls(bin_dir, config, sets)
        procs.start(net.argv("recorder", ["lcm-logger", f"--lcm-url={logger_url(url)}", "-f", "-q", loop_log]),
                    os.path.join(out, "logger.log"))
        time.sleep(0.5)  # subscribed before anyone publishes
        vision = procs.start(net.argv("vision", sup + ["--host", "vision"]), vision_log)
        rig = procs.start(net.argv("rig", sup + ["--host", "rig"]), rig_log)
        # The loop tracks (the rig owner's first tracked frame), and both have heard each other since.
        if not wait_for_line(rig_log, r"supervisor: first tracked frame", bounds["ready_timeout_s"], rig):
            return {}, [f"the loop did not track within {bounds['ready_timeout_s']} s; see {rig_log}"]
        time.sleep(bounds["settle_s"])
        cut_wall = time.time()
        net.set_link("vision", False)
        if case == "split_heals":
            if wait_for_line(vision_log, r"supervisor: takes over", 10.0, vision):
                time.sleep(bounds["heal_after_takeover_s"])
                heal_wall = time.time()
                net.set_link("vision", True)
                if wait_for_line(vision_log, r"supervisor: hands re-initialisation back", 10.0, vision):
                    time.sleep(bounds["run_after_heal_s"])  # the loop goes on: does it track again?
                    status_text = _status(net, bin_dir, config, sets, out)
            rcs = (rig.poll(), vision.poll())
        else:
            t_end = time.time() + timeout_s
            while time.time() < t_end and (rig.poll() is None or vision.poll() is None):
                time.sleep(0.05)
            rcs = (rig.poll(), vision.poll())
    finally:
        procs.stop_all()
        net.set_link("vision", True)
    cut_t = seconds_of_day(cut_wall)
    heal_t = None if heal_wall is None else seconds_of_day(heal_wall)
    rig_lines, vision_lines = log_lines(rig_log), log_lines(vision_log)
    facts = {"rig_rc": rcs[0], "vision_rc": rcs[1]}
    for key, lines, pattern in (("blank", rig_lines, r"projector: no command for .* content blanked"),
                                ("rig_safe", rig_lines, SAFE_LINE), ("vision_safe", vision_lines, SAFE_LINE),
                                ("vision_takeover", vision_lines, r"supervisor: takes over")):
        dt = _after(lines, cut_t, pattern)
        facts[f"{key}_after_s"] = dt
    if heal_t is not None:
        facts["healed_after_s"] = round(heal_t - cut_t, 3)
        facts["handback_after_heal_s"] = _after(vision_lines, heal_t, r"supervisor: hands re-initialisation back")
    tracked = tracked_answers_after(bin_dir, loop_log, heal_wall) if heal_wall is not None else 0
    facts["surface_tracked_after_heal"] = tracked
    return facts, check_split(case, cut_t, heal_t, rig_lines, vision_lines, rcs, status_text, tracked, bounds)


def tracked_answers_after(bin_dir, path, wall):
    """Surface answers TRACKED in the log at `path` that the logger received after `wall` (s since the epoch)."""
    st = lcmtypes.load(bin_dir)
    events = lcmlog.read(path, ["STICKIES_SURFACE"]) or []
    return sum(1 for e, m in lcmtypes.decode_all(events, st.surface_t)
               if e.utime > wall * 1e6 and m.status == st.surface_t.STATUS_TRACKED)
