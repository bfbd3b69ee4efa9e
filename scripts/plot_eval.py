#!/usr/bin/python3
"""Figures of a stickies-eval run (the paper's Figs. 8-15) from its CSVs.

usage: scripts/plot_eval.py OUT_DIR   (Debian's /usr/bin/python3 with python3-matplotlib)
Reads rms_surface.csv, rms_fiducial.csv, convergence.csv; writes PNGs beside them.
Curves are means over textures and polarities (paper: per method and sigma).
Convergence bars are the headline figures: over all trials of a condition
(fiducial_converged counts a trial whose surface diverged as not converged).
"""
import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"baseline": "--", "proposed": "-", "refined": ":"}
# refined runs the surface tracker twice (its curves hold both passes).
LABEL = {"refined": "refined (2 passes)"}


def label(method):
    return LABEL.get(method, method)


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fnum(s):
    return float(s) if s not in ("", "nan", "-nan") else float("nan")


def mean(xs):
    xs = [x for x in xs if x == x]
    return sum(xs) / len(xs) if xs else float("nan")


def curves(rows, interference, sigma_f=None):
    """(method, sigma_s) -> list of per-iteration means over textures/polarities."""
    acc = defaultdict(lambda: defaultdict(list))
    for r in rows:
        if r["interference"] != ("1" if interference else "0"):
            continue
        if sigma_f is not None and fnum(r["sigma_f"]) != sigma_f:
            continue
        acc[(r["method"], fnum(r["sigma_s"]))][int(r["iteration"])].append(fnum(r["rms_px"]))
    return {k: [mean(v[i]) for i in sorted(v)] for k, v in acc.items()}


def plot_rms(ax, cs, title):
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    sigmas = sorted({k[1] for k in cs})
    for (method, ss), ys in sorted(cs.items()):
        c = colors[sigmas.index(ss) % len(colors)]
        ax.plot(range(len(ys)), ys, STYLE.get(method, "-"), color=c,
                label=f"{label(method)}, $\\sigma_s$={ss:g}")
    ax.set_yscale("log")
    ax.set_xlabel("iteration")
    ax.set_ylabel("mean RMS corner error [px]")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)


def conv_table(rows, interference, key, by_texture=False):
    acc = defaultdict(list)
    for r in rows:
        if r["interference"] != ("1" if interference else "0") or r[key] == "":
            continue
        k = (r["method"], fnum(r["sigma_f"]) if interference else None, fnum(r["sigma_s"]))
        if by_texture:
            k = (r["method"], r["texture"], fnum(r["sigma_s"]))
        acc[k].append(fnum(r[key]))
    return {k: mean(v) for k, v in acc.items()}


def plot_conv(ax, table, groups, sigmas_s, title, group_label):
    width = 0.8 / max(1, len(groups))
    for gi, g in enumerate(groups):
        ys = [table.get(g + (ss,), float("nan")) for ss in sigmas_s]
        xs = [i + gi * width for i in range(len(sigmas_s))]
        ax.bar(xs, ys, width, label=group_label(g), hatch="//" if g[0] == "baseline" else None, alpha=0.85)
    ax.set_xticks([i + 0.4 - width / 2 for i in range(len(sigmas_s))])
    ax.set_xticklabels([f"$\\sigma_s$={s:g}" for s in sigmas_s])
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("frequency of convergence")
    ax.set_title(title)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="lower left", framealpha=0.9)


def main():
    if sys.argv[1:] == ["--version"]:
        print(Path(__file__).name, (Path(__file__).resolve().parent.parent / "VERSION").read_text().strip())
        return 0
    if sys.argv[1:] in (["--help"], ["-h"]):
        print(__doc__)
        return
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    surf = read(out / "rms_surface.csv")
    fid = read(out / "rms_fiducial.csv")
    conv = read(out / "convergence.csv")
    sigmas_f = sorted({fnum(r["sigma_f"]) for r in conv if r["interference"] == "1"})
    sigmas_s = sorted({fnum(r["sigma_s"]) for r in conv})
    methods = sorted({r["method"] for r in conv})
    textures = sorted({r["texture"] for r in conv})
    written = []

    def save(fig, name):
        fig.tight_layout()
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        written.append(name)

    if any(r["interference"] == "0" for r in conv):
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        plot_rms(ax, curves(surf, False), "surface tracking, no interference")
        ax.legend(fontsize=7, ncol=2)
        save(fig, "rms_surface_no_interference.png")
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        t = conv_table(conv, False, "surface_converged")
        plot_conv(ax, t, [(m, None) for m in methods], sigmas_s, "surface convergence, no interference",
                  lambda g: label(g[0]))
        save(fig, "cfreq_surface_no_interference.png")

    if sigmas_f:
        for data, name, what in ((surf, "rms_surface.png", "surface"), (fid, "rms_fiducial.png", "fiducial")):
            fig, axes = plt.subplots(len(sigmas_f), 1, figsize=(6.4, 3.0 * len(sigmas_f)), squeeze=False)
            for ax, sf in zip(axes[:, 0], sigmas_f):
                plot_rms(ax, curves(data, True, sf), f"{what} tracking, $\\sigma_f$={sf:g} px")
            axes[0, 0].legend(fontsize=7, ncol=2)
            save(fig, name)
        # One panel per method, one bar colour per sigma_f (or texture).
        for key, name, what, by_tex in (
                ("surface_converged", "cfreq_surface.png", "surface", False),
                ("fiducial_converged", "cfreq_fiducial.png", "fiducial, of all trials", False),
                ("surface_converged", "cfreq_surface_by_texture.png", "surface", True),
                ("fiducial_converged", "cfreq_fiducial_by_texture.png", "fiducial, of all trials", True)):
            fig, axes = plt.subplots(1, len(methods), figsize=(4.2 * len(methods), 3.8), squeeze=False,
                                     sharey=True)
            t = conv_table(conv, True, key, by_texture=by_tex)
            for ax, m in zip(axes[0], methods):
                if by_tex:
                    groups = [(m, tex) for tex in textures]
                    group_label = lambda g: g[1]  # noqa: E731
                    title = f"{label(m)}: {what} per texture"
                else:
                    groups = [(m, sf) for sf in sigmas_f]
                    group_label = lambda g: f"$\\sigma_f$={g[1]:g}"  # noqa: E731
                    title = f"{label(m)}: {what}"
                plot_conv(ax, t, groups, sigmas_s, title, group_label)
                if ax is not axes[0][0]:
                    ax.set_ylabel("")
            save(fig, name)
    print("plot_eval: wrote " + ", ".join(written))


if __name__ == "__main__":
    main()
