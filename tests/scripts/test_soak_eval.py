"""The soak's schedule, survival rule and log completeness on synthetic input."""
import os
import struct
import tempfile
import unittest

from stickies_scripts import soak_eval


def frame(wall, good=True, misaligned=False):
    return {"t_s": 0.0, "wall": wall, "align": 3.0 if misaligned else 0.5, "fid": 0.3,
            "track": good or misaligned, "shown": misaligned}


class SoakEvalTest(unittest.TestCase):
    def test_schedule_is_seeded_and_spaced(self):
        a = soak_eval.schedule(1, 5.0, 60.0, 4.0, 8.0)
        self.assertEqual(a, soak_eval.schedule(1, 5.0, 60.0, 4.0, 8.0))
        self.assertNotEqual(a, soak_eval.schedule(2, 5.0, 60.0, 4.0, 8.0))
        self.assertEqual(a[0]["at_s"], 5.0)
        for prev, ev in zip(a, a[1:]):
            self.assertGreaterEqual(ev["at_s"] - prev["at_s"], prev["dur_s"] + 4.0 - 1e-3)
        self.assertLessEqual(a[-1]["at_s"] + 4.0, 60.0)
        self.assertEqual(soak_eval.schedule(1, 5.0, 8.9, 4.0, 8.0), [])

    def test_trajectory_moves_the_sheet_away_for_each_leave(self):
        text = soak_eval.trajectory_csv([{"kind": "leave", "at_s": 10.0, "dur_s": 0.5},
                                         {"kind": "kill9", "at_s": 20.0, "dur_s": 0.0}], 0.5, 30.0)
        lines = text.splitlines()
        self.assertEqual(lines[0], "t_s,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg")
        self.assertEqual(lines[3], "9.5001,1000,0,0,0,0,0")
        self.assertEqual(lines[-1], "130.0,0,0,0,0,0,0")
        self.assertEqual(len(lines), 7)

    def test_survival(self):
        rows = [frame(100 + k * 0.01) for k in range(100)]  # 100.00 .. 100.99
        for k in range(10, 15):
            rows[k] = frame(rows[k]["wall"], good=False)
        rows[15] = frame(rows[15]["wall"], misaligned=True)
        injected = [{"kind": "kill9", "service": "controller", "at_s": 5.0, "dur_s": 0.0, "wall": 100.05, "note": ""},
                    {"kind": "drop", "service": "capture", "at_s": 6.0, "dur_s": 0.3, "wall": 100.5, "note": ""}]
        res = soak_eval.survival(injected, rows)
        self.assertTrue(res[0]["survived"])
        self.assertAlmostEqual(res[0]["recovered_ms"], 110.0, places=6)  # 20 good from 100.16
        self.assertEqual(res[0]["misaligned"], 1)
        self.assertIn("the next fault < 1 s after this one", res[0]["note"])
        self.assertEqual((res[1]["survived"], res[1]["recovered_ms"]), (True, 0.0))
        rows[90] = frame(rows[90]["wall"], good=False)  # bad with fewer than 20 frames after it
        self.assertFalse(soak_eval.survival(injected, rows)[1]["survived"])
        self.assertEqual(soak_eval.survival(injected[1:], [])[0]["note"], "no frames after the fault")

    def test_growth_of_the_longest_lived_process(self):
        samples = [(t, 10, "controller", 1000 + t, 20) for t in range(0, 10)]
        samples += [(t, 11, "controller", 5000, 30 + t) for t in range(5, 8)]
        g = soak_eval.growth(samples, 1.0)
        self.assertEqual(g["controller"]["pid"], 10)
        self.assertEqual((g["controller"]["rss_start_kb"], g["controller"]["rss_growth_kb"]), (1003, 6))
        self.assertEqual(g["controller"]["fd_growth"], 0)

    def test_published_counts_and_completeness(self):
        with tempfile.TemporaryDirectory() as d:
            def counts(name, url, slots):
                data = url.encode().ljust(256, b"\0")
                for ch, n in slots:
                    data += ch.encode().ljust(56, b"\0") + struct.pack("<Q", n)
                with open(os.path.join(d, name), "wb") as f:
                    f.write(data.ljust(256 + 64 * 32, b"\0"))
            counts("a.counts", "udpm://239.255.76.67:8001?ttl=0", [("STICKIES_FRAME", 10), ("STICKIES_CMD", 5)])
            counts("b.counts", "udpm://239.255.76.67:8001?ttl=0", [("STICKIES_FRAME", 2)])
            counts("c.counts", "udpm://239.255.76.67:8002?ttl=0", [("STICKIES_FRAME_RECORD", 7)])
            pub, files = soak_eval.published(d, 8001)
            self.assertEqual((pub, files), ({"STICKIES_FRAME": 12, "STICKIES_CMD": 5}, 2))
        c = soak_eval.completeness({"STICKIES_FRAME": 11, "STICKIES_CMD": 6, "STICKIES_EXTRA": 3}, pub, files)
        self.assertEqual((c["published"], c["logged"], c["lost"], c["counter_files"]), (17, 17, 1, 2))
        self.assertEqual(c["channels"]["STICKIES_CMD"], {"published": 5, "logged": 6, "lost": 0, "extra": 1})
        self.assertIsNone(c["channels"]["STICKIES_EXTRA"]["published"])


if __name__ == "__main__":
    unittest.main()
