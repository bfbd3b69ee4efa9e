"""The flags every script spells the same way.

  --bin-dir DIR     where the stickies binaries are (default $STICKIES_BIN, else PREFIX/bin for
                    the scripts installed in PREFIX/share/stickies/scripts, else build/bin),
                    as stickies-supervisor's --bin-dir
  --duration-s S    how long the loop runs, in seconds, as the config's run.duration_s
  --version         the script's name and the project version (VERSION)

The old spellings (--bin, --seconds, --minutes, --soak-minutes) still work
and print one line saying which flag replaces them.
"""
import argparse
import os
import sys


class _Deprecated(argparse.Action):
    """An old flag: warns, then stores its value (converted) where the new flag does."""

    def __init__(self, option_strings, dest, new, convert=str, **kw):
        self.new, self.convert = new, convert
        super().__init__(option_strings, dest, help=argparse.SUPPRESS, **kw)

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"{parser.prog}: {option_string} is deprecated, use {self.new}", file=sys.stderr)
        setattr(namespace, self.dest, self.convert(values))


def version():
    """The project version: VERSION at the top of the tree (share/stickies/VERSION when installed)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "VERSION")
    with open(path) as f:
        return f.read().strip()


def add_version(ap):
    """--version: "<script> <project version>", as every binary's."""
    ap.add_argument("--version", action="version", version=f"{os.path.basename(ap.prog)} {version()}")


def default_bin_dir():
    """$STICKIES_BIN; else PREFIX/bin when this is PREFIX/share/stickies/scripts (installed); else build/bin."""
    if os.environ.get("STICKIES_BIN"):
        return os.environ["STICKIES_BIN"]
    share = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    installed = os.path.join(os.path.dirname(os.path.dirname(share)), "bin")
    if (os.path.basename(share) == "stickies" and os.path.basename(os.path.dirname(share)) == "share"
            and os.path.isfile(os.path.join(installed, "stickies-supervisor"))):
        return installed
    return "build/bin"


def add_bin_dir(ap):
    """--bin-dir DIR into `bin` (and the old --bin)."""
    default = default_bin_dir()
    ap.add_argument("--bin-dir", dest="bin", metavar="DIR", default=default,
                    help=f"the stickies binaries (default {default}: $STICKIES_BIN; installed: PREFIX/bin; "
                         "else build/bin)")
    ap.add_argument("--bin", dest="bin", action=_Deprecated, new="--bin-dir")


def add_duration_s(ap, default, what, old=()):
    """--duration-s S into `duration_s`; `old`: (flag, seconds per unit) of the deprecated spellings."""
    ap.add_argument("--duration-s", dest="duration_s", type=float, default=default, metavar="S",
                    help=f"{what}, seconds (default {default:g})")
    for flag, scale in old:
        ap.add_argument(flag, dest="duration_s", action=_Deprecated, new="--duration-s",
                        convert=lambda v, s=scale: float(v) * s)
