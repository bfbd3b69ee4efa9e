# Sourced by the shell scripts (app, demo, evaluate, run-loop): where they
# run from, in the source tree or installed (PREFIX/share/stickies/scripts).
# Afterwards the working directory is the tree that holds configs/, scripts/
# and VERSION, and:
#   STICKIES_TREE      source | installed
#   stickies_bin       the binaries: build/bin, or PREFIX/bin when installed
#                      (STICKIES_BIN overrides)
#   stickies_out_root  where outputs go: out/ in the source tree; installed,
#                      out/ under the caller's directory, since PREFIX/share
#                      is not the user's (STICKIES_OUT_ROOT overrides)
#   stickies_path P    P as the caller meant it: relative paths given on the
#                      command line are the caller's, not the tree's
#   stickies_setup     run scripts/setup (apt + build) in the source tree; a
#                      no-op when installed, where the package holds the build
stickies_caller_pwd=$PWD
cd "$(dirname "$0")/.."
if [ -f CMakeLists.txt ] && [ -x scripts/setup ]; then
  STICKIES_TREE=source
  stickies_bin=${STICKIES_BIN:-build/bin}
  stickies_out_root=${STICKIES_OUT_ROOT:-out}
  stickies_setup() { scripts/setup "$@"; }
  stickies_path() { echo "$1"; }  # the tree is where users run from
else
  STICKIES_TREE=installed
  stickies_bin=${STICKIES_BIN:-$(cd ../../bin 2>/dev/null && pwd || echo /usr/bin)}
  stickies_out_root=${STICKIES_OUT_ROOT:-$stickies_caller_pwd/out}
  stickies_setup() { :; }
  stickies_path() { case $1 in /*) echo "$1" ;; *) echo "$stickies_caller_pwd/$1" ;; esac; }
fi
# Exported: a script run from this one (app -> run-loop) starts in this tree
# and would take it for the caller's directory.
export STICKIES_BIN=$stickies_bin STICKIES_OUT_ROOT=$stickies_out_root
[ -x "$stickies_bin/stickies-supervisor" ] || [ "$STICKIES_TREE" = source ] ||
  { echo "$(basename "$0"): no stickies-supervisor in $stickies_bin (installed tree $(pwd))" >&2; exit 1; }
