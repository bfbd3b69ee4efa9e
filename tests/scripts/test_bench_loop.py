"""bench-loop's CPU and wake-up columns from /proc samples (no loop is run)."""
import unittest

from stickies_scripts import bench_loop


def samples(rows):
    """[(t, {pid: (name, ticks, wakeups)})] from [(t, [(pid, name, ticks, wakeups), ...])]."""
    return [(t, {pid: (n, k, w) for pid, n, k, w in procs}) for t, procs in rows]


class CpuTableTest(unittest.TestCase):
    def test_window_cpu_and_wakeups(self):
        # rig_sim lives 0..5 s: the window is 1.0..4.6 s. Samples every 0.5 s;
        # capture uses 10 ticks (hz 100: 0.1 s) and wakes 400 times a second.
        rows = []
        for i in range(11):
            t = 0.5 * i
            rows.append((t, [(1, "rig-sim", 5 * i, 100 * i), (2, "capture", 5 * i, 200 * i)]))
        cpu, wake, window = bench_loop.cpu_table(samples(rows), 100)
        self.assertAlmostEqual(window, 3.6)
        self.assertAlmostEqual(cpu["capture"], 10.0)  # 5 ticks per 0.5 s at 100 Hz = 10 %
        self.assertAlmostEqual(wake["capture"], 400.0)
        self.assertAlmostEqual(wake["rig-sim"], 200.0)

    def test_two_processes_of_one_name_add_up(self):
        rows = [(0.5 * i, [(1, "rig-sim", 0, 0), (3, "lcm-logger", 0, 10 * i), (4, "lcm-logger", 0, 30 * i)])
                for i in range(11)]
        _, wake, _ = bench_loop.cpu_table(samples(rows), 100)
        self.assertAlmostEqual(wake["lcm-logger"], 80.0)

    def test_no_rig_no_table(self):
        self.assertEqual(bench_loop.cpu_table(samples([(0.0, [(2, "capture", 1, 1)])]), 100), ({}, {}, 0.0))


class WakeupsPerFrameTest(unittest.TestCase):
    def test_per_frame_and_pipeline_sum(self):
        r = {"achieved_fps": 400.0, "wakeups_per_s": {"capture": 1600.0, "controller": 800.0}}
        self.assertEqual(bench_loop.wakeups_per_frame(r, ["capture"]), "4.0")
        self.assertEqual(bench_loop.wakeups_per_frame(r, ["capture", "controller", "projector"]), "6.0")

    def test_unmeasured_is_a_dash(self):
        self.assertEqual(bench_loop.wakeups_per_frame({"achieved_fps": 400.0, "wakeups_per_s": {}}, ["capture"]), "-")
        self.assertEqual(bench_loop.wakeups_per_frame({"achieved_fps": None, "wakeups_per_s": {"capture": 1.0}},
                                                      ["capture"]), "-")

    def test_rows_end_with_the_wakeups(self):
        names = [n for n, _ in bench_loop.metric_rows()]
        self.assertEqual(names[-1], "wakeups_per_frame_pipeline")
        self.assertIn("wakeups_per_frame_rig_sim", names)
        self.assertLess(names.index("alignment_shown_p95_px"), names.index("wakeups_per_frame_rig_sim"))


if __name__ == "__main__":
    unittest.main()
