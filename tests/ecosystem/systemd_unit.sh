#!/usr/bin/env bash
# ctest ecosystem.systemd_unit: packaging/systemd/stickies-supervisor.service
# passes `systemd-analyze verify` (verify_unit.sh) with its ExecStart pointed
# at the build's stickies-supervisor (verify checks the binary exists; the
# installed unit itself is verified by deb_install.sh), and the check is
# not blind: the same unit with a misspelt key and with a bad Type= fails.
#   systemd_unit.sh UNIT BIN_DIR OUT_DIR
set -euo pipefail
unit=$1 bin=$2 out=$3
here=$(dirname "$0")
command -v systemd-analyze >/dev/null || { echo "SKIP: no systemd-analyze"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
sed "s|/usr/bin/stickies-supervisor|$bin/stickies-supervisor|" "$unit" >"$out/stickies-supervisor.service"
grep -q "^ExecStart=$bin/stickies-supervisor " "$out/stickies-supervisor.service" ||
  { echo "FAIL: $unit has no ExecStart=/usr/bin/stickies-supervisor line"; exit 1; }
"$here/verify_unit.sh" "$out/stickies-supervisor.service"
sed 's/^WatchdogSec=/WatchdogSek=/' "$out/stickies-supervisor.service" >"$out/misspelt-key.service"
sed 's/^Type=notify/Type=notfy/' "$out/stickies-supervisor.service" >"$out/bad-type.service"
for broken in misspelt-key bad-type; do
  if "$here/verify_unit.sh" "$out/$broken.service" >"$out/$broken.txt"; then
    echo "FAIL: verify_unit.sh passed the broken unit $out/$broken.service"; exit 1
  fi
  echo "broken unit $broken.service rejected: $(tail -1 "$out/$broken.txt")"
done
