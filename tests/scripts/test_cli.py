"""The scripts' shared flags (stickies_scripts/cli.py): one name for one
thing, the old spellings kept as aliases that warn and convert."""
import argparse
import contextlib
import io
import unittest

from stickies_scripts import cli


def parser():
    ap = argparse.ArgumentParser(prog="scripts/x")
    cli.add_bin_dir(ap)
    cli.add_duration_s(ap, 600.0, "the soak's length", old=[("--minutes", 60.0), ("--seconds", 1.0)])
    return ap


def parse(args):
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        a = parser().parse_args(args)
    return a, err.getvalue()


class CliTest(unittest.TestCase):
    def test_new_names_and_defaults(self):
        a, err = parse(["--bin-dir", "/b", "--duration-s", "12.5"])
        self.assertEqual((a.bin, a.duration_s, err), ("/b", 12.5, ""))
        a, _ = parse([])
        self.assertEqual(a.duration_s, 600.0)

    def test_old_names_warn_and_convert(self):
        a, err = parse(["--bin", "/old", "--minutes", "0.5"])
        self.assertEqual((a.bin, a.duration_s), ("/old", 30.0))
        self.assertIn("--bin is deprecated, use --bin-dir", err)
        self.assertIn("--minutes is deprecated, use --duration-s", err)
        a, err = parse(["--seconds", "7"])
        self.assertEqual(a.duration_s, 7.0)
        self.assertIn("--seconds is deprecated", err)

    def test_help_names_only_the_new_flags(self):
        text = parser().format_help()
        self.assertIn("--bin-dir", text)
        self.assertIn("--duration-s", text)
        for old in ("--bin ", "--minutes", "--seconds"):
            self.assertNotIn(old, text)


if __name__ == "__main__":
    unittest.main()
