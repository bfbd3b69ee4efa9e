"""/proc scanning on a child process this test starts."""
import os
import subprocess
import sys
import time
import unittest

from stickies_scripts import procs


class ProcsTest(unittest.TestCase):
    def setUp(self):
        # A child whose argv looks like a service's: --name and a --set marker.
        self.child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)", "--name", "fake_service",
                                       "--set", "run.instance=4321"])
        for _ in range(100):  # until it has exec'ed
            if procs.argv(self.child.pid) and "fake_service" in procs.argv(self.child.pid):
                break
            time.sleep(0.02)

    def tearDown(self):
        self.child.kill()
        self.child.wait()

    def test_children_and_argv(self):
        self.assertIn(self.child.pid, procs.children(os.getpid()))
        self.assertNotIn(os.getpid(), procs.children(os.getpid()))
        av = procs.argv(self.child.pid)
        self.assertEqual(av[-4:-1], ["fake_service", "--set", "run.instance=4321"])

    def test_service_lookup(self):
        self.assertEqual(procs.find_service("fake_service", "run.instance=4321"), self.child.pid)
        self.assertIsNone(procs.find_service("fake_service", "run.instance=432"))  # a whole element, not a prefix
        self.assertIsNone(procs.find_service("other", "run.instance=4321"))

    def test_usage(self):
        self.assertGreaterEqual(procs.cpu_ticks(self.child.pid), 0)
        rss, fds = procs.rss_fds(self.child.pid)
        self.assertGreater(rss, 0)
        self.assertGreaterEqual(fds, 3)

    def test_wakeups_count_sleeps(self):
        # A child that sleeps 20 times in 0.2 s wakes up at least 20 times.
        with subprocess.Popen([sys.executable, "-c", "import sys, time\nsys.stdin.readline()\n"
                               "[time.sleep(0.01) for _ in range(20)]\nprint('done', flush=True)\nsys.stdin.readline()"],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True) as c:
            before = procs.wakeups(c.pid)
            c.stdin.write("go\n")
            c.stdin.flush()
            self.assertEqual(c.stdout.readline().strip(), "done")
            self.assertGreaterEqual(procs.wakeups(c.pid) - before, 20)
            c.stdin.write("end\n")
            c.stdin.flush()

    def test_gone_process(self):
        self.child.kill()
        self.child.wait()
        self.assertIsNone(procs.argv(self.child.pid))
        self.assertIsNone(procs.rss_fds(self.child.pid))
        self.assertNotIn(self.child.pid, procs.children(os.getpid()))
        with self.assertRaises(OSError):
            procs.cpu_ticks(self.child.pid)
        with self.assertRaises(OSError):
            procs.wakeups(self.child.pid)

    def test_waiting_spare_until_it_ignores_sigusr1(self):
        # A fake spare: --standby in its argv; "promoted" when it starts to
        # ignore SIGUSR1, as services/support/standby.cpp does.
        code = ("import signal, sys; sys.stdin.readline(); signal.signal(signal.SIGUSR1, signal.SIG_IGN); "
                "print('promoted', flush=True); sys.stdin.readline()")
        argv = [sys.executable, "-c", code, "--name", "fake_service", "--set", "run.instance=999", "--standby"]
        with subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True) as spare:
            for _ in range(100):
                if procs.argv(spare.pid) and "--standby" in procs.argv(spare.pid):
                    break
                time.sleep(0.02)
            self.assertTrue(procs.waiting_spare(spare.pid))
            self.assertFalse(procs.waiting_spare(self.child.pid))  # no --standby
            self.assertIsNone(procs.find_service("fake_service", "run.instance=999"))  # a waiting spare is no service
            spare.stdin.write("\n")
            spare.stdin.flush()
            self.assertEqual(spare.stdout.readline().strip(), "promoted")
            self.assertFalse(procs.waiting_spare(spare.pid))
            self.assertEqual(procs.find_service("fake_service", "run.instance=999"), spare.pid)
            spare.kill()

    def test_names(self):
        self.assertEqual(procs.service_name(["/b/stickies-controller", "--name", "controller"]), "controller")
        self.assertEqual(procs.service_name(["/usr/bin/lcm-logger", "-q", "/o/loop.lcmlog", ""]),
                         "lcm-logger loop.lcmlog")
        self.assertEqual(procs.service_name(["/b/stickies-analyze", "x"]), "stickies-analyze")
        self.assertIsNone(procs.service_name(None))
        self.assertEqual(procs.program_name(["/b/stickies-rig-sim", "--config"]), "rig-sim")
        self.assertEqual(procs.program_name(["/bin/sh", "-c"]), "sh")


if __name__ == "__main__":
    unittest.main()
