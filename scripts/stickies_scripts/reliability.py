"""scripts/reliability: the README's reliability table from scripts/fuzz and
scripts/soak (or the summaries they left in OUT/fuzz, OUT/soak)."""
import argparse
import json
import os
import subprocess
import sys
import time

from . import cli


def log(msg):
    print(f"reliability: {msg}", file=sys.stderr, flush=True)


def main(args=None):
    ap = argparse.ArgumentParser(prog="scripts/reliability")
    cli.add_version(ap)
    ap.add_argument("--fuzz-runs", type=int, default=1000000)
    cli.add_duration_s(ap, 600.0, "the soak's length", old=[("--soak-minutes", 60.0)])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-fuzz", action="store_true")
    ap.add_argument("--no-soak", action="store_true")
    ap.add_argument("--out", default="out")
    a = ap.parse_args(args)

    fuzz_json = os.path.join(a.out, "fuzz", "summary.json")
    fuzz_note = ""
    if not a.no_fuzz:
        if os.path.exists("scripts/fuzz"):
            log(f"scripts/fuzz --runs {a.fuzz_runs}")
            r = subprocess.run(["scripts/fuzz", "--runs", str(a.fuzz_runs)])
            if r.returncode != 0:
                fuzz_note = f"scripts/fuzz exited {r.returncode}"
        else:
            fuzz_note = "scripts/fuzz is not in this tree"
    fuzz = None
    if os.path.exists(fuzz_json):
        with open(fuzz_json) as f:
            fuzz = json.load(f)
    elif not fuzz_note:
        fuzz_note = f"no {fuzz_json}"

    soak_dir = os.path.join(a.out, "soak")
    if not a.no_soak:
        log(f"scripts/soak --duration-s {a.duration_s:g} --seed {a.seed}")
        subprocess.run(["scripts/soak", "--duration-s", str(a.duration_s), "--seed", str(a.seed), "--out", soak_dir],
                       stdout=subprocess.DEVNULL)
    soak = None
    if os.path.exists(os.path.join(soak_dir, "summary.json")):
        with open(os.path.join(soak_dir, "summary.json")) as f:
            soak = json.load(f)

    lines = ["| what | inputs / faults | crashes | sanitizer reports | survived | records lost | misaligned frames shown |",
             "|---|---|---|---|---|---|---|"]
    if fuzz:
        for t in fuzz.get("targets", []):
            req = t.get("requested_inputs")
            short = f" of {req} requested" if req and t.get("inputs", 0) < req else ""
            lines.append(f"| fuzz `{t.get('name')}` | {t.get('inputs')} inputs{short}, {t.get('seconds')} s | {t.get('crashes')} | "
                         f"{t.get('sanitizer_reports')} | - | - | - |")
    else:
        lines.append(f"| fuzz | not run: {fuzz_note} | - | - | - | - | - |")
    if soak:
        lost = soak.get("records_lost")
        logged = sum(c.get("logged", 0) for c in soak.get("completeness", {}).values())
        pub = sum(c.get("published", 0) for c in soak.get("completeness", {}).values())
        lines.append(f"| soak {soak['loop_s']:g} s, seed {soak['seed']} | {soak['faults_injected']} faults | "
                     f"{'0' if soak['supervisor_exit'] == 0 else 'supervisor exit ' + str(soak['supervisor_exit'])} | - | "
                     f"{soak['faults_survived']} / {soak['faults_injected']} | {lost} of {pub} ({logged} logged) | "
                     f"{soak['misaligned_frames']} ({soak['misaligned_leave_vanish']} as the sheet vanishes) |")
    else:
        lines.append(f"| soak | not run: no {soak_dir}/summary.json | - | - | - | - | - |")
    hdr = f"scripts/reliability, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.cpu_count()} CPUs"
    if soak:
        hdr += (f"; soak load {soak['load_1m_start']:.1f} -> {soak['load_1m_end']:.1f}, not tracking "
                f"{soak['time_not_tracking_s']:.2f} s, fd growth max {soak['max_fd_growth']}, RSS growth max "
                f"{soak['max_rss_growth_kb']} kB")
    print(hdr + "\n\n" + "\n".join(lines))


if __name__ == "__main__":
    main()
