"""scripts/faults' decisions on a synthetic run: frames.csv written here and
a supervisor_t series (supervision.Status) with known times."""
import os
import tempfile
import unittest

from stickies_scripts import fault_eval, frames
from stickies_scripts.supervision import (C_BACKOFF, C_EXITED, C_RUNNING, C_STARTING, RUNNING, SAFE, Child,
                                          RunLog, Status)

T = 1000.0  # the fault
DT = 0.0025  # 400 Hz


def status(t, controller=None, state=RUNNING, losses=0, attempt=0, request=-1, capture=None):
    kids = {"capture": capture or Child(77, C_RUNNING, 0, "", 0.0)}
    if controller:
        kids["controller"] = controller
    return Status(t, state, "", "TRACKING", attempt, request, losses, kids)


def write_frames(path, kinds, t_start, t_s0=0.0):
    """One frame a DT from t_start: 'g' good, 's' shown misaligned, 'b' no TRACK command."""
    with open(path, "w") as f:
        f.write("seq,t_s,exposure_utime,alignment_rms,fiducial_err,track_cmd,misaligned_shown\n")
        for k, c in enumerate(kinds):
            wall_us = round((t_start + k * DT) * 1e6)
            align, track, shown = {"g": (0.5, 1, 0), "s": (3.0, 1, 1), "b": (0.5, 0, 0)}[c]
            f.write(f"{k},{t_s0 + k * DT:.4f},{wall_us},{align},0.3,{track},{shown}\n")
    return frames.read(path)


class FaultEvalTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.csv = os.path.join(self.dir.name, "frames.csv")
        # 2 s before the fault (one misaligned frame 0.5 s before it), 4 misaligned
        # frames from the fault on, no TRACK command until +0.1 s, then good.
        kinds = ["g"] * 800
        kinds[600] = "s"
        kinds += ["s"] * 4 + ["b"] * 36 + ["g"] * 400
        self.rows = write_frames(self.csv, kinds, T - 2.0)

    def tearDown(self):
        self.dir.cleanup()

    def test_misaligned_and_resume(self):
        resume_ms, misaligned = fault_eval.resume_after(self.rows, T)
        self.assertAlmostEqual(resume_ms, 100.0, places=3)
        self.assertEqual(misaligned, 4)
        self.assertEqual(fault_eval.shown_between(self.rows, T, T + 0.5), 4)
        self.assertEqual(fault_eval.shown_between(self.rows, T - 1.0, T), 1)

    def test_resume_is_zero_when_nothing_goes_bad_within_a_second(self):
        rows = write_frames(self.csv, ["g"] * 420 + ["s"] + ["g"] * 100, T)  # bad 1.05 s after
        self.assertEqual(fault_eval.resume_after(rows, T), (0.0, 1))
        self.assertEqual(fault_eval.resume_after(rows, T + 100.0), (None, 0))  # no frames after it

    def test_never_resumed(self):
        rows = write_frames(self.csv, ["g"] * 10 + ["b"] * 100 + ["g"] * 19, T)
        self.assertEqual(fault_eval.resume_after(rows, T), (None, 0))

    def test_kill9(self):
        statuses = [status(T - 0.5, Child(100, C_RUNNING, 0, "", T - 0.51)),
                    status(T + 0.03, Child(0, C_BACKOFF, 0, "signal 9 (Killed)", T - 0.01)),
                    status(T + 0.20, Child(200, C_STARTING, 1, "signal 9 (Killed)", 0.0, T + 0.1996)),
                    status(T + 0.28, Child(200, C_RUNNING, 1, "signal 9 (Killed)", T + 0.27, T + 0.1996),
                           attempt=1, request=5),
                    status(T + 0.30, Child(200, C_RUNNING, 1, "signal 9 (Killed)", T + 0.29, T + 0.1996),
                           attempt=2, request=6)]
        run = RunLog(statuses, True, [T + 0.25, T + 0.29])
        row = fault_eval.evaluate("kill9_controller", "controller", T, self.rows, run, 0)
        self.assertAlmostEqual(row["detect_ms"], 30.0, places=3)
        self.assertAlmostEqual(row["restart_ms"], 280.0, places=3)
        # The new process' start to its first heartbeat (the first state with both), not a later heartbeat.
        self.assertAlmostEqual(row["listen_ms"], 70.4, places=3)
        self.assertAlmostEqual(row["resume_ms"], 100.0, places=3)
        self.assertEqual((row["misaligned"], row["in_0.5s"], row["base_1s"]), (4, 4, 1))
        self.assertEqual(row["how"], "resume, re-init (2 attempts)")
        self.assertEqual(fault_eval.how([1.0, 2.0], False, 3), "re-init (2 attempts), SAFE (exit 3)")
        self.assertEqual(fault_eval.how([], False, []), "-")

    def test_stop_counts_only_the_hang(self):
        run = Child(100, C_RUNNING, 0, "", T)
        statuses = [status(T - 0.5, run),
                    status(T + 0.01, run, capture=Child(78, C_STARTING, 1, "exit 1", 0.0)),  # another child
                    status(T + 0.045, Child(0, C_BACKOFF, 0, "hung: progress flat for 0.03 s (killed)", T))]
        row = fault_eval.evaluate("stop_controller", "controller", T, self.rows, RunLog(statuses, False, []), 0)
        self.assertAlmostEqual(row["detect_ms"], 45.0, places=3)
        self.assertIsNone(row["restart_ms"])
        exit_only = statuses[:2] + [status(T + 0.05, Child(0, C_BACKOFF, 0, "signal 9 (Killed)", T))]
        run = RunLog(exit_only, False, [])
        self.assertIsNone(fault_eval.evaluate("stop_controller", "controller", T, self.rows, run, 0)["detect_ms"])
        # kill9 of the same: any exit counts.
        self.assertAlmostEqual(fault_eval.evaluate("kill9_controller", "controller", T, self.rows, run, 0)["detect_ms"],
                               50.0, places=3)

    def test_a_state_from_before_the_fault_is_not_its_detection(self):
        statuses = [status(T - 0.2, Child(0, C_BACKOFF, 0, "signal 9 (Killed)", 0.0)),
                    status(T - 0.1, Child(100, C_RUNNING, 1, "signal 9 (Killed)", T - 0.1)),
                    status(T + 0.5, Child(100, C_RUNNING, 1, "signal 9 (Killed)", T + 0.4))]
        row = fault_eval.evaluate("kill9_controller", "controller", T, self.rows, RunLog(statuses, False, []), 0)
        self.assertIsNone(row["detect_ms"])
        self.assertIsNone(row["restart_ms"])

    def test_crashloop(self):
        statuses = [status(T, Child(0, C_BACKOFF, 0, "signal 9 (Killed)", 0.0)),
                    status(T + 0.1, Child(101, C_RUNNING, 1, "signal 9 (Killed)", T + 0.1)),
                    status(T + 0.2, Child(0, C_BACKOFF, 1, "signal 9 (Killed)", 0.0)),
                    status(T + 0.3, Child(102, C_RUNNING, 2, "signal 9 (Killed)", T + 0.3)),
                    status(T + 0.5, Child(0, C_EXITED, 2, "signal 9 (Killed)", 0.0)),
                    status(T + 0.504, Child(0, C_EXITED, 2, "signal 9 (Killed)", 0.0), state=SAFE)]
        row = fault_eval.evaluate("crashloop", "controller", T + 0.3, [], RunLog(statuses, False, []), 3)
        self.assertAlmostEqual(row["detect_ms"], 4.0, places=3)
        self.assertEqual(row["how"], "SAFE (exit 3)")
        row = fault_eval.evaluate("crashloop", "controller", T, [], RunLog(statuses[:-1], False, []), 1)
        self.assertIsNone(row["detect_ms"])
        self.assertEqual(row["how"], "no SAFE (exit 1)")

    def test_reinit_user(self):
        # The state counting the request comes with the next 2 Hz status; the init request at once.
        statuses = [status(T - 1.0, losses=0), status(T + 0.4, losses=1, attempt=1, request=3)]
        row = fault_eval.evaluate("reinit_user", None, T, self.rows, RunLog(statuses, False, [T - 3.0, T + 0.012]), 0)
        self.assertAlmostEqual(row["detect_ms"], 12.0, places=3)
        self.assertIsNone(row["restart_ms"])
        self.assertEqual(row["how"], "re-init (2 attempts)")

    def test_leave_counts_the_loss_after_the_sheet_left(self):
        # Rig time 0 at T - 2 s: the sheet goes at 2.5 s (wall T + 0.5) and is back at 3.0 s (T + 1.0).
        kinds = ["g"] * 1000 + ["b"] * 200 + ["b"] * 19 + ["s"] + ["g"] * 200
        rows = write_frames(self.csv, kinds, T - 2.0)
        gone, back = T + 0.5, T + 1.0
        statuses = [status(T - 6.0, losses=1, attempt=1, request=1), status(gone + 0.3, losses=2, attempt=1, request=2)]
        inits = [T - 6.0, gone + 0.06]  # a loss long before the leave, then the leave's
        row = fault_eval.evaluate("leave", None, None, rows, RunLog(statuses, False, inits), 0)
        self.assertAlmostEqual(row["detect_ms"], 60.0, places=3)
        self.assertAlmostEqual(row["resume_ms"], 50.0, places=3)  # 19 frames without a command, 1 misaligned
        self.assertEqual(row["misaligned"], 1)
        self.assertEqual((row["in_0.5s"], row["base_1s"]), (0, 0))
        self.assertAlmostEqual(back - gone, 0.5)

    def test_not_injected(self):
        row = fault_eval.evaluate("kill9_controller", "controller", None, self.rows, RunLog([], False, []), 0)
        self.assertEqual([row[k] for k in ("detect_ms", "restart_ms", "resume_ms", "misaligned")], [None] * 4)
        self.assertEqual(row["how"], "")


if __name__ == "__main__":
    unittest.main()
