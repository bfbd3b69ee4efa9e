"""run.instance (common/util/run_instance.h): one integer gives a run its
LCM ports and shm names. The values come from stickies-config, which
resolves a config as the services do, so they are derived in one place.
"""
import os
import subprocess
import sys

BASE_PORT = 7667  # the control port of instance 0; instance N uses BASE_PORT + 2N and the next one
KEYS = ["lcm.url", "lcm.bulk_url", "transport.ring", "rig.camera_ring"]


def from_port(port):
    """The instance whose control port is `port`, or port + 1 when that is even: the old --port flags."""
    if port <= BASE_PORT:
        sys.exit(f"--port {port}: must be above {BASE_PORT} (the ports of run.instance 0)")
    return (port - BASE_PORT + 1) // 2


def url_port(url):
    """The port of an LCM URL ("udpm://239.255.76.67:7667?ttl=0" -> 7667)."""
    return int(url.split("?")[0].rsplit(":", 1)[1])


class Instance:
    """The resolved values of one run.instance."""

    def __init__(self, number, values):
        self.number = number
        self.url, self.bulk_url, self.ring, self.camera_ring = (values[k] for k in KEYS)
        self.port, self.bulk_port = url_port(self.url), url_port(self.bulk_url)

    @property
    def set(self):
        """The --set option that selects this instance (also what marks its processes' argv)."""
        return f"run.instance={self.number}"

    def shm_paths(self):
        """The /dev/shm files of its rings (the services leave them)."""
        return [f"/dev/shm{self.ring}", f"/dev/shm{self.camera_ring}"]


def resolve(bin_dir, config, number, sets=()):
    """Instance `number` of `config` with `sets` applied, as stickies-config prints it."""
    exe = os.path.join(bin_dir, "stickies-config")
    argv = [exe, "--config", config]
    for s in list(sets) + [f"run.instance={number}"]:
        argv += ["--set", s]
    try:
        r = subprocess.run(argv + KEYS, capture_output=True, text=True)
    except OSError as e:
        sys.exit(f"cannot run {exe} ({e}): build it (ninja -C build stickies-config) or pass --bin")
    if r.returncode != 0:
        sys.exit(f"{exe}: {r.stderr.strip()}")
    lines = r.stdout.splitlines()
    if len(lines) != len(KEYS):
        sys.exit(f"{exe}: expected {len(KEYS)} lines, got {r.stdout!r}")
    return Instance(number, dict(zip(KEYS, lines)))
