"""The flags every script spells the same way.

  --bin-dir DIR     where the stickies binaries are (default $STICKIES_BIN, else build/bin),
                    as stickies-supervisor's --bin-dir
  --duration-s S    how long the loop runs, in seconds, as the config's run.duration_s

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


def add_bin_dir(ap):
    """--bin-dir DIR into `bin` (and the old --bin)."""
    ap.add_argument("--bin-dir", dest="bin", metavar="DIR", default=os.environ.get("STICKIES_BIN", "build/bin"),
                    help="the stickies binaries (default: $STICKIES_BIN, else build/bin)")
    ap.add_argument("--bin", dest="bin", action=_Deprecated, new="--bin-dir")


def add_duration_s(ap, default, what, old=()):
    """--duration-s S into `duration_s`; `old`: (flag, seconds per unit) of the deprecated spellings."""
    ap.add_argument("--duration-s", dest="duration_s", type=float, default=default, metavar="S",
                    help=f"{what}, seconds (default {default:g})")
    for flag, scale in old:
        ap.add_argument(flag, dest="duration_s", action=_Deprecated, new="--duration-s",
                        convert=lambda v, s=scale: float(v) * s)
