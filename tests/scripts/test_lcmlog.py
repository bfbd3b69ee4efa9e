"""The LCM log reader and the supervisor_t series on a log written by
lcm::LogFile (stickies-scripts-log-writer; $STICKIES_LOG_WRITER), decoded
with the generated types ($STICKIES_LCMTYPES_PY) without `import lcm`."""
import os
import subprocess
import sys
import tempfile
import unittest

from stickies_scripts import lcmlog, lcmtypes, supervision

T0 = 1_700_000_000_000_000


class LcmLogTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.path = os.path.join(cls.dir.name, "loop.lcmlog")
        subprocess.run([os.environ["STICKIES_LOG_WRITER"], cls.path], check=True)
        cls.types = lcmtypes.load()

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_events_in_order_with_channel_and_receive_time(self):
        ev = lcmlog.read(self.path)
        self.assertEqual([e.channel for e in ev], ["STICKIES_SUPERVISOR", "STICKIES_SUPERVISOR", "STICKIES_TEMPLATES",
                                                   "STICKIES_OTHER", "STICKIES_MODE", "STICKIES_MODE",
                                                   "STICKIES_SUPERVISOR"])
        self.assertEqual([e.number for e in ev], [0, 1, 2, 3, 4, 5, 6])
        self.assertEqual(ev[0].utime, T0 + 10)
        self.assertEqual(lcmlog.channel_counts(self.path),
                         {"STICKIES_SUPERVISOR": 3, "STICKIES_TEMPLATES": 1, "STICKIES_OTHER": 1, "STICKIES_MODE": 2})
        self.assertEqual(len(lcmlog.read(self.path, {"STICKIES_TEMPLATES"})), 1)

    def test_missing_file(self):
        self.assertIsNone(lcmlog.read(os.path.join(self.dir.name, "none.lcmlog")))
        self.assertIsNone(lcmlog.channel_counts(os.path.join(self.dir.name, "none.lcmlog")))

    def test_rate(self):
        # Three events over 0.28 s.
        self.assertAlmostEqual(lcmlog.rate_hz(self.path, "STICKIES_SUPERVISOR"), 2 / 0.28, places=6)
        self.assertIsNone(lcmlog.rate_hz(self.path, "STICKIES_TEMPLATES"))

    def test_truncated_and_damaged_logs_end_at_the_last_whole_event(self):
        with open(self.path, "rb") as f:
            data = f.read()
        whole = lcmlog.read(self.path)
        events, used = lcmlog.parse(data[:-3])
        self.assertEqual(len(events), len(whole) - 1)
        self.assertLess(used, len(data))
        damaged = bytearray(data)
        second = lcmlog.HEADER.size + len(whole[0].channel) + len(whole[0].data)
        damaged[second] ^= 0xFF  # the second event's sync word
        self.assertEqual(len(lcmlog.parse(bytes(damaged))[0]), 1)

    def test_tail_returns_what_was_appended(self):
        with open(self.path, "rb") as f:
            data = f.read()
        grow = os.path.join(self.dir.name, "grow.lcmlog")
        tail = lcmlog.Tail(grow)
        self.assertEqual(tail.poll(), [])
        with open(grow, "wb") as f:
            f.write(data[:50])
            f.flush()
            first = tail.poll()
            f.write(data[50:])
        rest = tail.poll()
        self.assertEqual([e.number for e in first + rest], list(range(7)))
        self.assertEqual(tail.poll(), [])

    def test_supervisor_series_and_resume(self):
        statuses, resumed, inits = supervision.read_log(self.path, self.types)
        self.assertTrue(resumed)
        self.assertEqual(inits, [(T0 + 50_000) / 1e6])  # the supervisor's request, not the user's
        self.assertEqual([s.t for s in statuses], [T0 / 1e6, (T0 + 30_000) / 1e6, (T0 + 280_000) / 1e6])
        c = [s.children["controller"] for s in statuses]
        self.assertEqual([x.pid for x in c], [100, 0, 200])
        self.assertEqual([x.state for x in c], [supervision.C_RUNNING, supervision.C_BACKOFF, supervision.C_RUNNING])
        self.assertEqual(c[1].last_exit, "signal 9 (Killed)")
        self.assertEqual(c[2].restarts, 1)
        self.assertAlmostEqual(c[2].heartbeat_t, (T0 + 275_000) / 1e6)
        self.assertEqual(statuses[0].children["capture"].pid, 77)
        self.assertEqual(statuses[0].reinit_state, "TRACKING")
        self.assertTrue(supervision.tracking(lcmlog.read(self.path), self.types))

    def test_types_need_no_lcm_module(self):
        self.assertNotIn("lcm", sys.modules)


if __name__ == "__main__":
    unittest.main()
