"""/proc scanning: which processes a run started, and what they use."""
import os
import signal


def pids():
    """Every process id now in /proc."""
    return [int(d) for d in os.listdir("/proc") if d.isdigit()]


def argv(pid):
    """The command line of `pid` as a list, None when it is gone."""
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            raw = f.read()
    except OSError:
        return None
    return [x.decode(errors="replace") for x in raw.split(b"\0")]


def _stat_fields(pid):
    """/proc/PID/stat after the command name (which may hold spaces): field 3 on."""
    with open(f"/proc/{pid}/stat") as f:
        s = f.read()
    return s[s.rindex(")") + 2:].split()


def children(ppid):
    """The direct children of `ppid`."""
    out = []
    for pid in pids():
        try:
            if int(_stat_fields(pid)[1]) == ppid:
                out.append(pid)
        except (OSError, ValueError, IndexError):
            pass
    return out


def cpu_ticks(pid):
    """utime + stime of `pid` in clock ticks (os.sysconf('SC_CLK_TCK') a second); raises OSError when gone."""
    rest = _stat_fields(pid)
    return int(rest[11]) + int(rest[12])


def wakeups(pid):
    """Voluntary context switches of every thread of `pid` (each one a sleep ended by a wake-up: a message, a
    timer), summed; raises OSError when gone. A count, not a time; but on a loaded machine a thread often finds
    several messages waiting when it runs, so the count per message falls as the load rises."""
    n = 0
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            with open(f"/proc/{pid}/task/{tid}/status") as f:
                n += next(int(line.split()[1]) for line in f if line.startswith("voluntary_ctxt_switches:"))
        except (OSError, StopIteration, ValueError):
            pass  # a thread that ended between the listing and the read
    return n


def rss_fds(pid):
    """(VmRSS kB, open fds) of `pid`, None when it is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            rss = next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
        return rss, len(os.listdir(f"/proc/{pid}/fd"))
    except (OSError, StopIteration, ValueError):
        return None


def waiting_spare(pid, av=None):
    """True for a warm spare not yet promoted (supervisor.standby): its argv has
    --standby and it does not ignore SIGUSR1, which a spare starts to ignore
    when it is promoted (services/support/standby.cpp). Such a process runs
    no part of the loop: faults, samples and growth are about the others."""
    av = av if av is not None else argv(pid)
    if not av or "--standby" not in av:
        return False
    try:
        with open(f"/proc/{pid}/status") as f:
            ign = next(int(line.split()[1], 16) for line in f if line.startswith("SigIgn:"))
    except (OSError, StopIteration, ValueError):
        return False
    return not ign & (1 << (signal.SIGUSR1 - 1))


def service_name(av):
    """The stickies service an argv runs: its --name, "lcm-logger FILE", or the program's name."""
    if not av:
        return None
    if "--name" in av and av.index("--name") + 1 < len(av):
        return av[av.index("--name") + 1]
    if os.path.basename(av[0]) == "lcm-logger":
        last = [x for x in av if x]
        return "lcm-logger " + os.path.basename(last[-1]) if last else "lcm-logger"
    return os.path.basename(av[0]) if av[0] else None


def program_name(av):
    """The program of an argv without the "stickies-" prefix (rig-sim, lcm-logger, sh)."""
    if not av:
        return None
    n = os.path.basename(av[0])
    return n[len("stickies-"):] if n.startswith("stickies-") else n


def find_service(service, marker):
    """The pid of the process running `service` (--name SERVICE) whose argv has the element `marker` (not a waiting spare)."""
    for pid in pids():
        av = argv(pid)
        if av and service_name(av) == service and "--name" in av and marker in av and not waiting_spare(pid, av):
            return pid
    return None
