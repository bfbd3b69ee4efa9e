"""ctest ecosystem.sd_notify: stickies-supervisor under a fake systemd. A unix
datagram socket stands in for NOTIFY_SOCKET (with WATCHDOG_USEC = 2 s); a
short lock-step run must send, from the supervisor's own pid, READY=1 first,
WATCHDOG=1 while the loop runs, and STOPPING=1 last. The unit file in
packaging/systemd sets what the service needs.
  sd_notify.py BIN_DIR SIM_YAML UNIT_FILE INSTANCE"""
import os
import socket
import struct
import subprocess
import sys
import tempfile
import time


def main():
    bin_dir, config, unit, instance = sys.argv[1:5]
    bad = []
    text = open(unit).read()
    for key in ("Type=notify", "WatchdogSec=", "User=", "LimitRTPRIO=", "LimitMEMLOCK=", "Restart=",
                "ExecStart=/usr/bin/stickies-supervisor"):
        if key not in text:
            bad.append(f"{unit} has no {key}")
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "notify")
        s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        s.bind(path)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_PASSCRED, 1)
        s.settimeout(0.2)
        env = dict(os.environ, NOTIFY_SOCKET=path, WATCHDOG_USEC="2000000")
        env.pop("WATCHDOG_PID", None)
        sup = subprocess.Popen([os.path.join(bin_dir, "stickies-supervisor"), "--config", config,
                                "--set", f"run.instance={instance}", "--set", "run.duration_s=3",
                                "--set", "rig.clock=lockstep", "--set", "supervisor.startup_grace_s=30",
                                "--set", "supervisor.liveness_timeout_s=10"], env=env)
        got = []  # (seconds since start, sender pid, message)
        t0 = time.monotonic()
        while time.monotonic() - t0 < 150:
            try:
                msg, anc, _, _ = s.recvmsg(4096, socket.CMSG_SPACE(struct.calcsize("3i")))
                pid = next((struct.unpack("3i", data[:12])[0] for lvl, typ, data in anc
                            if lvl == socket.SOL_SOCKET and typ == socket.SCM_CREDENTIALS), -1)
                got.append((time.monotonic() - t0, pid, msg.decode(errors="replace").strip()))
            except socket.timeout:
                if sup.poll() is not None:
                    break
        if sup.poll() is None:
            sup.kill()
            bad.append("the supervisor did not finish within 150 s")
        sup.wait()
    for t, pid, m in got:
        print(f"{t:7.2f} s  pid {pid}  {m}")
    msgs = [m for _, _, m in got]
    if any(pid != sup.pid for _, pid, _ in got):
        bad.append(f"a message not from the supervisor (pid {sup.pid})")
    if not msgs or msgs[0] != "READY=1":
        bad.append("READY=1 is not the first message")
    if not msgs or msgs[-1] != "STOPPING=1":
        bad.append("STOPPING=1 is not the last message")
    pings = [t for t, _, m in got if m == "WATCHDOG=1"]
    if len(pings) < 2:
        bad.append(f"{len(pings)} WATCHDOG=1 while the loop ran (expected one every 1-1.5 s)")
    elif max(b - a for a, b in zip(pings, pings[1:])) > 2.0:
        bad.append("WATCHDOG=1 gaps above WatchdogSec (2 s)")
    for b in bad:
        print("FAIL:", b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
