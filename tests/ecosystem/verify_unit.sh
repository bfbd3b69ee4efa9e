#!/usr/bin/env bash
# verify_unit.sh UNIT_FILE: `systemd-analyze verify` finds nothing to say
# about UNIT_FILE. It exits 0 on unknown keys and unparsable values (it only
# warns, "ignoring"), so any line it prints is a failure too.
set -uo pipefail
unit=$1
msg=$(systemd-analyze verify "$unit" 2>&1)
rc=$?
if [ $rc -ne 0 ] || [ -n "$msg" ]; then
  echo "FAIL: systemd-analyze verify $unit: exit $rc"
  printf '%s\n' "$msg"
  exit 1
fi
echo "systemd-analyze verify $unit: clean"
