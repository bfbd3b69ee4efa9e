"""Every script in scripts/ answers --help: exit 0, its usage on stdout,
naming its flags, and only the current spellings (--bin-dir, --duration-s;
the old ones are deprecated aliases, stickies_scripts/cli.py); and
--version: exit 0, "<script> <project version>" as the binaries print it
(VERSION; $STICKIES_VERSION is CMake's PROJECT_VERSION)."""
import os
import subprocess
import unittest

SCRIPTS = os.path.join(os.environ.get("STICKIES_SOURCE_DIR", "../.."), "scripts")

# What each script's help must name. A new script must be added here.
FLAGS = {
    "app": ["NAME", "--set"],
    "bench-loop": ["--duration-s", "--bin-dir", "--out", "--fps", "--instance"],
    "demo": ["--set"],
    "evaluate": ["--out"],
    "experiment": ["--set"],
    "faults": ["--duration-s", "--bin-dir", "--out", "--only", "--instance"],
    "fuzz": ["--runs", "--only", "--no-build"],
    "install-udev": ["--user", "--usbfs-mb", "--dry-run"],
    "lcm-logger": ["--lcm-url", "--split-mb"],
    "lcm-logplayer-gui": ["--bulk", "--lcm-url", "--config"],
    "lcm-spy": ["--bulk", "--lcm-url", "--config", "--jar"],
    "multihost": ["--mode", "--duration-s", "--bin-dir", "--work", "--realtime-goal"],
    "plot_eval.py": ["OUT_DIR"],
    "plot_loop.py": ["DIR"],
    "reliability": ["--duration-s", "--out", "--fuzz-runs", "--no-fuzz", "--no-soak"],
    "run-loop": ["NAME", "--set"],
    "setup": ["STICKIES_WERROR"],
    "soak": ["--duration-s", "--bin-dir", "--out", "--seed", "--check"],
    "startup-times": ["--bin-dir", "--out", "--runs"],
    "test": ["--all", "--sanitize", "--tsan"],
}
DEPRECATED = ["--bin ", "--bin=", "--seconds", "--minutes", "--soak-minutes"]


def scripts():
    return sorted(n for n in os.listdir(SCRIPTS) if os.path.isfile(os.path.join(SCRIPTS, n)))


class HelpTest(unittest.TestCase):
    def test_every_script_is_listed(self):
        self.assertEqual(scripts(), sorted(FLAGS))

    def test_help_exits_0_and_names_the_flags(self):
        for name in scripts():
            with self.subTest(script=name):
                p = subprocess.run([os.path.join(SCRIPTS, name), "--help"], stdin=subprocess.DEVNULL,
                                   capture_output=True, text=True, timeout=60)
                self.assertEqual(p.returncode, 0, f"{name} --help: exit {p.returncode}\n{p.stderr}")
                for flag in FLAGS.get(name, []):
                    self.assertIn(flag, p.stdout, f"{name} --help does not name {flag}")
                for old in DEPRECATED:
                    self.assertNotIn(old, p.stdout, f"{name} --help still names {old.strip()}")

    def test_version_exits_0_and_prints_the_project_version(self):
        version = os.environ["STICKIES_VERSION"]
        for name in scripts():
            with self.subTest(script=name):
                p = subprocess.run([os.path.join(SCRIPTS, name), "--version"], stdin=subprocess.DEVNULL,
                                   capture_output=True, text=True, timeout=60)
                self.assertEqual(p.returncode, 0, f"{name} --version: exit {p.returncode}\n{p.stderr}")
                self.assertEqual(p.stdout, f"{name} {version}\n")


if __name__ == "__main__":
    unittest.main()
