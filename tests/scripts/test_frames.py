"""frames.csv rows and the good / misaligned predicates."""
import math
import os
import tempfile
import unittest

from stickies_scripts import frames

CSV = """seq,t_s,exposure_utime,alignment_rms,fiducial_err,track_cmd,misaligned_shown,other
0,0.0000,1700000000000000,0.5,0.3,1,0,x
1,0.0025,1700000002500000,2.5,0.4,1,1,x
2,0.0050,,nan,,0,0,x
3,0.0075,1700000007500000,1.9,,1,0,x
"""


class FramesTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.dir.name, "frames.csv")
        with open(self.path, "w") as f:
            f.write(CSV)

    def tearDown(self):
        self.dir.cleanup()

    def test_rows(self):
        rows = frames.read(self.path)
        self.assertEqual(len(rows), 4)
        self.assertEqual(rows[1], {"t_s": 0.0025, "wall": 1700000002.5, "align": 2.5, "fid": 0.4, "track": True,
                                   "shown": True})
        self.assertTrue(math.isnan(rows[2]["wall"]) and math.isnan(rows[2]["align"]) and math.isnan(rows[2]["fid"]))
        self.assertFalse(rows[2]["track"])
        self.assertEqual([r["t_s"] for r in frames.read(self.path, with_wall_only=True)], [0.0, 0.0025, 0.0075])

    def test_predicates(self):
        rows = frames.read(self.path)
        self.assertEqual([frames.good(r) for r in rows], [True, False, False, False])  # 3: fiducial not tracked
        self.assertEqual([frames.misaligned(r) for r in rows], [False, True, False, False])
        self.assertEqual(frames.first_at(rows, 0.001), rows[1]["wall"])
        self.assertIsNone(frames.first_at(rows, 1.0))

    def test_missing_columns_read_as_nan(self):
        with open(self.path, "w") as f:
            f.write("t_s\n0.5\n")
        r = frames.read(self.path)[0]
        self.assertEqual(r["t_s"], 0.5)
        self.assertTrue(math.isnan(r["wall"]))
        self.assertFalse(r["track"] or r["shown"])


if __name__ == "__main__":
    unittest.main()
