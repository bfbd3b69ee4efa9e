"""The scripts' shared flags (stickies_scripts/cli.py): one name for one
thing, the old spellings kept as aliases that warn and convert."""
import argparse
import contextlib
import importlib.util
import io
import os
import shutil
import tempfile
import unittest
from unittest import mock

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


class InstalledTreeTest(unittest.TestCase):
    """cli.py as installed (PREFIX/share/stickies/scripts/stickies_scripts):
    the binaries are PREFIX/bin, the version is PREFIX/share/stickies/VERSION."""

    def test_paths_resolve_in_the_installed_tree(self):
        with tempfile.TemporaryDirectory() as prefix:
            pkg = os.path.join(prefix, "share", "stickies", "scripts", "stickies_scripts")
            os.makedirs(pkg)
            shutil.copy(cli.__file__, pkg)
            with open(os.path.join(prefix, "share", "stickies", "VERSION"), "w") as f:
                f.write("9.8.7\n")
            os.makedirs(os.path.join(prefix, "bin"))
            open(os.path.join(prefix, "bin", "stickies-supervisor"), "w").close()
            spec = importlib.util.spec_from_file_location("installed_cli", os.path.join(pkg, "cli.py"))
            installed = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(installed)
            with mock.patch.dict(os.environ, {"STICKIES_BIN": ""}):
                self.assertEqual(installed.default_bin_dir(), os.path.join(prefix, "bin"))
            with mock.patch.dict(os.environ, {"STICKIES_BIN": "/elsewhere"}):
                self.assertEqual(installed.default_bin_dir(), "/elsewhere")
            self.assertEqual(installed.version(), "9.8.7")

    def test_the_source_tree_default_is_build_bin(self):
        with mock.patch.dict(os.environ, {"STICKIES_BIN": ""}):
            self.assertEqual(cli.default_bin_dir(), "build/bin")


if __name__ == "__main__":
    unittest.main()
