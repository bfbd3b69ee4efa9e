"""scripts/multihost's pieces that need no root: which namespaces are a
dead run's leftovers, the bounds on a report, the loggers' URL, the
failover checks on a rig log."""
import unittest

from stickies_scripts import multihost

BOUNDS = {"min_frames": 350, "max_alignment_p50_px": 0.7, "max_alignment_p95_px": 1.3,
          "max_dropped_frames_fraction": 0.0, "max_lost_frames_fraction": 0.05,
          "no_restarts": True, "channels_published": ["STICKIES_FRAME", "STICKIES_SURFACE"]}


def report(**kw):
    r = {"frames": 400, "dropped_frames": 0, "lost_frames": 0, "alignment_rms_px": {"p50": 0.5, "p95": 0.9},
         "log": {"records_missing_total": 0, "records_missing": {},
                 "publish_counts": {"STICKIES_FRAME": 400, "STICKIES_SURFACE": 400}}}
    r.update(kw)
    return r


class MultihostTest(unittest.TestCase):
    def test_stale_namespaces_are_those_of_dead_runs(self):
        names = ["stkmh12-rig", "stkmh12-vision", "stkmh99-recorder", "other", "stkmhx-rig", "stkmh5"]
        self.assertEqual(multihost.stale_namespaces(names, lambda pid: pid == 99), ["stkmh12-rig", "stkmh12-vision"])

    def test_a_good_report_passes(self):
        self.assertEqual(multihost.check_report(report(), BOUNDS), [])

    def test_each_bound_fails(self):
        self.assertTrue(multihost.check_report(report(frames=100), BOUNDS))
        self.assertTrue(multihost.check_report(report(alignment_rms_px={"p50": 0.8, "p95": 0.9}), BOUNDS))
        self.assertTrue(multihost.check_report(report(alignment_rms_px={"p50": 0.5, "p95": None}), BOUNDS))
        self.assertTrue(multihost.check_report(report(dropped_frames=1), BOUNDS))
        self.assertEqual(multihost.check_report(report(lost_frames=20), BOUNDS), [])  # 5 %: at the bound
        self.assertTrue(multihost.check_report(report(lost_frames=21), BOUNDS))

    def test_an_incomplete_or_unknown_log_fails(self):
        r = report()
        r["log"] = {"records_missing_total": 3, "records_missing": {"STICKIES_FRAME": 3, "STICKIES_MODE": 0},
                    "publish_counts": r["log"]["publish_counts"]}
        fails = multihost.check_report(r, BOUNDS)
        self.assertEqual(len(fails), 1)
        self.assertIn("{'STICKIES_FRAME': 3}", fails[0])
        r["log"] = {"records_missing_total": None}
        self.assertTrue(any("not known" in f for f in multihost.check_report(r, BOUNDS)))

    def test_restarts_fail_where_bounded(self):
        r = report(multihost_restarts={"rig": ["controller"], "vision": []})
        fails = multihost.check_report(r, BOUNDS)
        self.assertEqual(fails, ["children restarted: rig: controller"])
        self.assertEqual(multihost.check_report(r, {**BOUNDS, "no_restarts": False}), [])

    def test_a_host_without_counts_fails(self):
        r = report()
        del r["log"]["publish_counts"]["STICKIES_SURFACE"]  # the vision host's counts did not arrive
        fails = multihost.check_report(r, BOUNDS)
        self.assertEqual(len(fails), 1)
        self.assertIn("STICKIES_SURFACE", fails[0])

    def test_an_injected_clock_offset_must_be_found_and_taken_off(self):
        good = report(clocks={"shift_ms": {"vision": -250.2}, "error_bound_ms": {"vision": 0.1}},
                      latency_ms={"surface_in": {"p50": 0.4}, "controller_in": {"p50": 0.3}})
        b = {**BOUNDS, "vision_clock_offset_ms": 250.0}
        self.assertEqual(multihost.check_report(good, b), [])
        self.assertTrue(multihost.check_report(report(), b))  # no estimate at all
        off = dict(good, clocks={"shift_ms": {"vision": -240.0}, "error_bound_ms": {"vision": 0.1}})
        self.assertTrue(any("moved by" in f for f in multihost.check_report(off, b)))
        mixed = dict(good, latency_ms={"surface_in": {"p50": 250.4}, "controller_in": {"p50": -249.6}})
        self.assertEqual(len(multihost.check_report(mixed, b)), 2)
        self.assertEqual(multihost.check_report(mixed, {**b, "cross_host_latencies": False}), [])
        self.assertEqual(multihost.check_report(mixed, BOUNDS), [])  # nothing injected: not checked

    def test_logger_url_gets_at_least_32_mb(self):
        # The URLs of configs/two_hosts.yaml, which opts in with lcm.multi_host: true.
        self.assertEqual(multihost.logger_url("udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304"),
                         "udpm://239.255.76.67:7667?ttl=1&recv_buf_size=33554432")
        self.assertEqual(multihost.logger_url("udpm://239.255.76.67:7668?ttl=1&recv_buf_size=67108864"),
                         "udpm://239.255.76.67:7668?ttl=1&recv_buf_size=67108864")
        self.assertEqual(multihost.logger_url("udpm://239.255.76.67:7667?ttl=1"),
                         "udpm://239.255.76.67:7667?ttl=1&recv_buf_size=33554432")


# A rig log of the vision_dies case, killed at 10:00:00.000.
KILL_T = 10 * 3600.0
VISION_DIES = [
    "[09:59:59.900] [supervisor] [info] supervisor: first tracked frame 500 with templates 7",
    "[10:00:00.118] [projector] [warning] projector: no command for 100 ms: content blanked",
    "[10:00:02.980] [supervisor] [error] supervisor: SAFE: host vision lost: no supervisor status for 3.0 s: ...",
]
VISION_BOUNDS = {"max_blank_s": 0.25, "safe_after_s": (2.45, 4.0), "safe_reason": "host vision lost"}
TAKEOVER = [
    "[10:00:01.480] [supervisor] [warning] supervisor: takes over re-initialisation: host vision lost: no ...",
    "[10:00:02.950] [supervisor] [error] supervisor: SAFE: host vision lost: no supervisor status for 3.0 s: ...",
]
TAKEOVER_BOUNDS = {"takeover_after_s": (0.95, 2.5), "safe_after_s": (2.45, 4.0), "safe_reason": "host vision lost"}
STATUS = ("supervisor host rig pid 5: RUNNING\n  re-init: INIT attempt 1 (request 9), 1 losses, 0 recoveries, "
          "0 late replies ignored; last: taken over (host vision lost: no supervisor status for 1.5 s)\n")


def parsed(lines):
    out = []
    for line in lines:
        h, m, s = line[1:13].split(":")
        out.append((int(h) * 3600 + int(m) * 60 + float(s), line))
    return out


class FailoverCheckTest(unittest.TestCase):
    def test_log_lines_read_the_stamps(self):
        import tempfile
        with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as f:
            f.write("\n".join(VISION_DIES) + "\nunstamped\n")
        got = multihost.log_lines(f.name)
        self.assertEqual(len(got), 3)
        self.assertAlmostEqual(got[1][0], KILL_T + 0.118)

    def test_a_good_vision_death_passes(self):
        self.assertEqual(multihost.check_failover("vision_dies", KILL_T, parsed(VISION_DIES), 3, None, VISION_BOUNDS), [])

    def test_a_late_or_missing_blank_fails(self):
        late = [VISION_DIES[0], VISION_DIES[1].replace("00.118", "00.300"), VISION_DIES[2]]
        self.assertIn("blanked 300 ms", " ".join(
            multihost.check_failover("vision_dies", KILL_T, parsed(late), 3, None, VISION_BOUNDS)))
        none = [VISION_DIES[0], VISION_DIES[2]]
        self.assertTrue(multihost.check_failover("vision_dies", KILL_T, parsed(none), 3, None, VISION_BOUNDS))

    def test_a_loss_before_the_kill_is_inconclusive(self):
        lost = VISION_DIES[:1] + ["[09:59:59.950] [supervisor] [info] supervisor: re-init attempt 1 (request 2): ..."] + \
            VISION_DIES[1:]
        fails = multihost.check_failover("vision_dies", KILL_T, parsed(lost), 3, None, VISION_BOUNDS)
        self.assertIn("inconclusive", " ".join(fails))

    def test_safe_out_of_its_window_or_no_exit_3_fails(self):
        early = VISION_DIES[:2] + [VISION_DIES[2].replace("02.980", "01.000")]
        self.assertTrue(multihost.check_failover("vision_dies", KILL_T, parsed(early), 3, None, VISION_BOUNDS))
        self.assertTrue(multihost.check_failover("vision_dies", KILL_T, parsed(VISION_DIES), 0, None, VISION_BOUNDS))

    def test_takeover_needs_the_line_and_the_status(self):
        self.assertEqual(multihost.check_failover("owner_dies_takeover", KILL_T, parsed(TAKEOVER), 3, STATUS,
                                                  TAKEOVER_BOUNDS), [])
        self.assertTrue(multihost.check_failover("owner_dies_takeover", KILL_T, parsed(TAKEOVER), 3,
                                                 STATUS.replace("taken over", "x"), TAKEOVER_BOUNDS))
        self.assertTrue(multihost.check_failover("owner_dies_takeover", KILL_T, parsed(TAKEOVER[1:]), 3, STATUS,
                                                 TAKEOVER_BOUNDS))


# A network split at 10:00:00.000 (the vision host's link cut).
SPLIT_SAFE_RIG = ["[10:00:02.700] [supervisor] [error] supervisor: SAFE: host vision lost: no supervisor status for 3.0 s"]
SPLIT_SAFE_VISION = ["[10:00:01.300] [supervisor] [error] supervisor: SAFE: the re-initialisation owner host rig lost: ..."]
SPLIT_SAFE_BOUNDS = {"vision_safe_after_s": (0.95, 2.5), "rig_safe_after_s": (2.45, 4.0)}
SPLIT_HEALS_VISION = [
    "[10:00:01.300] [supervisor] [warning] supervisor: takes over re-initialisation: host rig lost: no supervisor ...",
    "[10:00:02.800] [supervisor] [info] supervisor: hands re-initialisation back: host rig owns re-initialisation again",
]
SPLIT_HEALS_BOUNDS = {"takeover_after_s": (0.95, 2.5), "handback_within_s": 2.0, "min_tracked_after_heal": 200}
HEAL_T = KILL_T + 2.3
STATUS_RIG_OWNS = "supervisor host rig pid 5: RUNNING\n  re-init: TRACKING attempt 1 (request 9), ...\n"


class SplitCheckTest(unittest.TestCase):
    def test_both_sides_safe_in_their_windows(self):
        self.assertEqual(multihost.check_split("split_safe", KILL_T, None, parsed(SPLIT_SAFE_RIG),
                                               parsed(SPLIT_SAFE_VISION), (3, 3), None, 0, SPLIT_SAFE_BOUNDS), [])
        # the vision side never decided, or the rig went SAFE too early, or did not exit 3
        self.assertTrue(multihost.check_split("split_safe", KILL_T, None, parsed(SPLIT_SAFE_RIG), [], (3, None), None,
                                              0, SPLIT_SAFE_BOUNDS))
        early = ["[10:00:01.000] [supervisor] [error] supervisor: SAFE: host vision lost: ..."]
        self.assertTrue(multihost.check_split("split_safe", KILL_T, None, parsed(early), parsed(SPLIT_SAFE_VISION),
                                              (3, 3), None, 0, SPLIT_SAFE_BOUNDS))
        self.assertTrue(multihost.check_split("split_safe", KILL_T, None, parsed(SPLIT_SAFE_RIG),
                                              parsed(SPLIT_SAFE_VISION), (0, 3), None, 0, SPLIT_SAFE_BOUNDS))

    def test_a_healed_split_hands_back_and_tracks_again(self):
        self.assertEqual(multihost.check_split("split_heals", KILL_T, HEAL_T, [], parsed(SPLIT_HEALS_VISION),
                                               (None, None), STATUS_RIG_OWNS, 900, SPLIT_HEALS_BOUNDS), [])
        # tracking did not come back (the trackers ignored the owner's requests)
        fails = multihost.check_split("split_heals", KILL_T, HEAL_T, [], parsed(SPLIT_HEALS_VISION), (None, None),
                                      STATUS_RIG_OWNS, 0, SPLIT_HEALS_BOUNDS)
        self.assertTrue(any("did not track again" in f for f in fails), fails)
        # no hand-back, two owners in the status, or a side that went SAFE
        self.assertTrue(multihost.check_split("split_heals", KILL_T, HEAL_T, [], parsed(SPLIT_HEALS_VISION[:1]),
                                              (None, None), STATUS_RIG_OWNS, 900, SPLIT_HEALS_BOUNDS))
        two = STATUS_RIG_OWNS + "supervisor host vision pid 6: RUNNING\n  re-init: INIT attempt 1 (request 10)\n"
        self.assertTrue(multihost.check_split("split_heals", KILL_T, HEAL_T, [], parsed(SPLIT_HEALS_VISION),
                                              (None, None), two, 900, SPLIT_HEALS_BOUNDS))
        self.assertTrue(multihost.check_split("split_heals", KILL_T, HEAL_T, parsed(SPLIT_SAFE_RIG),
                                              parsed(SPLIT_HEALS_VISION), (None, None), STATUS_RIG_OWNS, 900,
                                              SPLIT_HEALS_BOUNDS))


if __name__ == "__main__":
    unittest.main()
