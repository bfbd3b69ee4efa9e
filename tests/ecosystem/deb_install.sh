#!/usr/bin/env bash
# ctest ecosystem.deb_install: the .deb installs and its binaries run.
#   deb_install.sh CMAKE BUILD_DIR OUT_DIR VERSION INSTANCE
# 1. deb_package.cmake: cpack -G DEB from the build tree as it is, Depends
#    and contents checked, unpacked supervisor --help.
# 2. dpkg -i: its Depends must resolve against the installed system (an
#    unmet one leaves it unconfigured: exit 1, the test fails).
# 3. From a scratch folder outside the source and build trees, with a clean
#    environment: the installed stickies-supervisor --help and --version,
#    stickies-controller --version, --print-config of the installed config,
#    stickies-analyze's figure script in /usr/share/stickies, the installed
#    scripts' --version and --bin-dir default (/usr/bin), the installed
#    unit through systemd-analyze verify, and a 0.5 s lock-step loop of the
#    installed services from the installed config (its logs and report), and
#    the installed scripts/run-loop from a user folder (outputs land there).
# 4. dpkg --purge, also when a step fails (trap); then none of its files is
#    left. Exit 77 (ctest: skipped, not passed) when not root, or when a
#    stickies package or any file of the .deb is on the machine already:
#    someone's install is neither replaced nor removed.
set -euo pipefail
cmake=$1 build=$2 out=$3 version=$4 instance=$5
here=$(cd "$(dirname "$0")" && pwd)
start=$(date +%s%N)
elapsed() { echo "$(( ($(date +%s%N) - start) / 1000000 )) ms"; }

"$cmake" -DBUILD="$build" -DOUT="$out" -P "$here/deb_package.cmake"
deb=$(ls "$out"/*.deb)
echo "built and checked $deb after $(elapsed)"

if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: dpkg -i needs root (CI runs as root); only the package was built and checked"
  exit 77
fi
if dpkg-query -W stickies >/dev/null 2>&1; then
  echo "SKIP: a stickies package is on this machine already ($(dpkg-query -W -f='${Version} ${Status}' stickies)):" \
       "not replacing or removing it"
  exit 77
fi
# Files only (dpkg-deb -c: "./usr/bin/x"); directories like /usr/bin are shared.
dpkg-deb -c "$deb" | awk '$1 !~ /^d/ {sub(/^\./, "", $6); print $6}' >"$out/files.txt"
while read -r f; do
  if [ -e "$f" ] || [ -L "$f" ]; then
    echo "SKIP: $f exists already (an install outside dpkg?): the package would overwrite it and its purge delete it"
    exit 77
  fi
done <"$out/files.txt"

work=$(mktemp -d /tmp/stickies-deb-install.XXXXXX)
installed=0
cleanup() {
  local rc=$?
  if [ "$installed" = 1 ]; then
    if ! dpkg --purge stickies >"$out/purge.log" 2>&1; then
      echo "FAIL: dpkg --purge stickies:"; cat "$out/purge.log"; rc=1
    fi
    local left=0
    while read -r f; do
      if [ -e "$f" ]; then echo "FAIL: $f left after dpkg --purge"; left=1; fi
    done <"$out/files.txt"
    if dpkg-query -W stickies >/dev/null 2>&1; then echo "FAIL: dpkg still knows stickies after --purge"; left=1; fi
    if [ $left = 0 ]; then echo "purged: no file of the package left ($(wc -l <"$out/files.txt") files)"; else rc=1; fi
  fi
  rm -rf "$work"
  echo "deb_install: exit $rc after $(elapsed)"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

installed=1  # before dpkg -i: a failed configure leaves the package unpacked
dpkg -i "$deb"
status=$(dpkg-query -W -f='${Status}' stickies)
[ "$status" = "install ok installed" ] || { echo "FAIL: dpkg -i left stickies '$status'"; exit 1; }
echo "dpkg -i $deb: $status after $(elapsed)"

cd "$work"
run() { env -i PATH=/usr/bin:/bin HOME="$work" "$@"; }
expect() {  # expect WHAT REGEX TEXT
  if ! grep -Eq -- "$2" <<<"$3"; then echo "FAIL: $1 does not match '$2':"; printf '%s\n' "$3"; exit 1; fi
}
expect "stickies-supervisor resolved on PATH" '^/usr/bin/stickies-supervisor$' "$(run sh -c 'command -v stickies-supervisor')"
expect "stickies-supervisor --help" '--config' "$(run stickies-supervisor --help)"
version_re=${version//./[.]}
expect "stickies-supervisor --version" "^stickies-supervisor $version_re( |$)" "$(run stickies-supervisor --version)"
expect "stickies-controller --version" "^stickies-controller $version_re( |$)" "$(run stickies-controller --version)"
config=/usr/share/stickies/configs/sim.yaml
expect "stickies-supervisor --print-config of $config" 'camera_fps: [0-9]' \
       "$(run stickies-supervisor --config $config --allowed-config-dir /usr/share/stickies/configs --print-config)"
expect "stickies-analyze --help (default --plot-script)" '/usr/share/stickies/scripts/plot_loop.py' \
       "$(run stickies-analyze --help)"
expect "the installed scripts/demo --version" "^demo $version_re$" "$(run /usr/share/stickies/scripts/demo --version)"
expect "the installed scripts/startup-times --help (default --bin-dir)" 'default /usr/bin' \
       "$(run /usr/share/stickies/scripts/startup-times --help)"
"$here/verify_unit.sh" /usr/lib/systemd/system/stickies-supervisor.service

run stickies-supervisor --config $config --set run.out="$work/run" --set run.duration_s=0.5 \
    --set run.instance="$instance" --set supervisor.startup_grace_s=30 --set supervisor.liveness_timeout_s=10 \
    >"$out/loop.txt" 2>&1 || { echo "FAIL: the installed loop exited $?:"; tail -30 "$out/loop.txt"; exit 1; }
for f in logs/supervisor.log logs/controller.log logs/projector.log loop.lcmlog report.json; do
  [ -s "$work/run/$f" ] || { echo "FAIL: the installed loop wrote no $f"; ls -R "$work/run"; exit 1; }
done
echo "installed loop: $(ls "$work/run" | tr '\n' ' ')after $(elapsed)"

# The installed shell scripts run from any directory: binaries from /usr/bin,
# configs from /usr/share/stickies, outputs under the caller's directory.
mkdir -p "$work/user"
(cd "$work/user" && run /usr/share/stickies/scripts/run-loop smoke --set run.duration_s=0.3 \
    --set run.instance="$instance" --set supervisor.startup_grace_s=30 --set supervisor.liveness_timeout_s=10) \
    >"$out/run-loop.txt" 2>&1 || { echo "FAIL: the installed scripts/run-loop exited $?:"; tail -30 "$out/run-loop.txt"; exit 1; }
[ -s "$work/user/out/smoke/report.json" ] ||
  { echo "FAIL: the installed run-loop wrote no out/smoke/report.json under the caller's directory"; ls -R "$work/user"; exit 1; }
[ ! -e /usr/share/stickies/out ] || { echo "FAIL: the installed run-loop wrote into /usr/share/stickies/out"; exit 1; }
echo "installed run-loop: $(grep -c . "$out/run-loop.txt") lines, report under the caller's out/ after $(elapsed)"
