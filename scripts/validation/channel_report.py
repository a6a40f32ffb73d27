#!/usr/bin/env python3
"""Compare channel runs (fast-flow output folders with statistics/profile_y.csv) with the DNS of
Moser, Kim & Mansour (1999) at Re_tau = 178 and write docs/validation/channel.md with SVG plots.
Used by scripts/validation/channel.sh.

  channel_report.py OUT.md LABEL=OUTDIR [LABEL=OUTDIR ...]

Units of the case: h = 1, u_tau = 1 (nominal, set by the body force), nu = 1/180; so U+ = U and
y+ = 180 * (distance to the nearer wall). The LES profile is folded about the centre line."""
import csv
import json
import math
import os
import re
import sys

SHARED = "../shared/data/channel-retau180"
NU = 1.0 / 180.0


def mkm():
    yp, up = [], []
    for line in open(os.path.join(SHARED, "chan180.means")):
        if line.startswith("#") or not line.strip():
            continue
        v = [float(x) for x in line.split()]
        yp.append(v[1]), up.append(v[2])
    return yp, up


def interp(xs, ys, x):
    if x <= xs[0]:
        return ys[0]
    for i in range(len(xs) - 1):
        if x <= xs[i + 1]:
            f = (x - xs[i]) / (xs[i + 1] - xs[i])
            return ys[i] + f * (ys[i + 1] - ys[i])
    return ys[-1]


def cpu_seconds(log):
    try:
        t = open(log).read()
    except OSError:
        return float("nan")
    u = re.search(r"User time \(seconds\): ([0-9.]+)", t)
    s = re.search(r"System time \(seconds\): ([0-9.]+)", t)
    return float(u.group(1)) + float(s.group(1)) if u and s else float("nan")


def analyse(label, out):
    rows = list(csv.DictReader(open(os.path.join(out, "statistics", "profile_y.csv"))))
    y = [float(r["y"]) for r in rows]
    U = [float(r["U"]) for r in rows]
    n = len(y)
    tau_b, tau_t = NU * U[0] / y[0], NU * U[-1] / (2.0 - y[-1])
    u_tau = math.sqrt(0.5 * (tau_b + tau_t))
    # fold: pair j with n-1-j
    half = n // 2
    yp = [y[j] / NU for j in range(half)]
    Uf = [0.5 * (U[j] + U[n - 1 - j]) for j in range(half)]
    ref_y, ref_u = mkm()
    ref = [interp(ref_y, ref_u, v) for v in yp]
    signed_err = [(a - b) / b for a, b in zip(Uf, ref)]
    err = [abs(e) for e in signed_err]
    err_scaled = [abs(a / u_tau - interp(ref_y, ref_u, v * u_tau)) / interp(ref_y, ref_u, v * u_tau) for a, v in zip(Uf, yp)]
    # bulk velocity: integrate the cell-centred profile with the cell widths (faces from the centres)
    faces = [0.0]
    for j in range(n - 1):
        faces.append(2 * y[j] - faces[-1])
    faces.append(2.0)
    ub = sum(U[j] * (faces[j + 1] - faces[j]) for j in range(n)) / 2.0
    hist = list(csv.DictReader(open(os.path.join(out, "history.csv"))))
    try:
        summ = json.load(open(os.path.join(out, "summary.json")))
    except OSError:  # still running or stopped: the tables written so far
        summ = {"t_s": float(hist[-1]["t"]), "final_step": int(float(hist[-1]["step"])),
                "wall_s": float(hist[-1]["wall_s"]), "status": "partial (no summary.json)",
                "cells": math.prod(int(v) for v in os.environ["CHANNEL_GRID"].split("x")) if "CHANNEL_GRID" in os.environ else None,
                "grid": None}
    return {
        "label": label, "out": out, "y_plus": yp, "U": Uf, "ref": ref, "err": err, "signed_err": signed_err, "err_scaled": err_scaled,
        "max_err": max(err), "mean_err": sum(err) / len(err), "max_err_scaled": max(err_scaled),
        "u_tau": u_tau, "tau_b": tau_b, "tau_t": tau_t, "re_tau": u_tau / NU, "ub": ub,
        "uc": 0.5 * (U[half - 1] + U[n - half]) if n % 2 == 0 else U[half],
        "samples": int(float(rows[0]["samples"])), "T": float(rows[0]["averaging_time_s"]),
        "t_end": summ["t_s"], "steps": summ["final_step"], "run_steps": summ.get("steps", summ["final_step"]), "cells": summ["cells"], "wall_s": summ["wall_s"],
        "status": summ["status"],
        "grid": "x".join(str(summ["grid"][a]["cells"]) for a in "xyz") if summ["grid"] else os.environ.get("CHANNEL_GRID", "?"),
        "cpu_s": cpu_seconds(out.rstrip("/") + ".log"),
        "t": [float(r["t"]) for r in hist[::10]], "ke": [float(r["kinetic_energy"]) for r in hist[::10]],
    }


def mkm_bulk():
    yp, up = mkm()
    y = [v / 178.12 for v in yp]
    return sum(0.5 * (up[i] + up[i + 1]) * (y[i + 1] - y[i]) for i in range(len(y) - 1))


COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf"]


def svg_plot(path, series, xlabel, ylabel, xlog=False, title=""):
    """Minimal SVG line plot: series = [(label, xs, ys, colour, dashed)]."""
    W, H, L, R, T, B = 640, 420, 70, 20, 30, 55
    xs = [x for s in series for x in s[1] if (x > 0 or not xlog)]
    ys = [v for s in series for v in s[2]]
    fx = (lambda v: math.log10(v)) if xlog else (lambda v: v)
    x0, x1 = fx(min(xs)), fx(max(xs))
    if xlog:
        x0, x1 = math.floor(x0), math.ceil(x1)
    y0, y1 = min(0.0, min(ys)), max(ys) * 1.05
    px = lambda v: L + (fx(v) - x0) / (x1 - x0) * (W - L - R)
    py = lambda v: H - B - (v - y0) / (y1 - y0) * (H - T - B)
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{W/2}" y="18" text-anchor="middle" font-size="14">{title}</text>',
         f'<rect x="{L}" y="{T}" width="{W-L-R}" height="{H-T-B}" fill="none" stroke="black"/>']
    if xlog:
        ticks = [10 ** e for e in range(int(x0), int(x1) + 1)]
    else:
        step = 10 ** math.floor(math.log10((x1 - x0) / 2))
        if (x1 - x0) / step < 4:
            step /= 2
        first = math.ceil(x0 / step) * step
        ticks = [first + i * step for i in range(0, 100) if first + i * step <= x1 + 1e-9]
    for t in ticks:
        o.append(f'<line x1="{px(t):.1f}" y1="{H-B}" x2="{px(t):.1f}" y2="{H-B+5}" stroke="black"/>')
        o.append(f'<text x="{px(t):.1f}" y="{H-B+18}" text-anchor="middle">{t:g}</text>')
    ystep = 10 ** math.floor(math.log10((y1 - y0) / 4))
    if (y1 - y0) / ystep > 10:
        ystep *= 5
    v = math.ceil(y0 / ystep) * ystep
    while v <= y1:
        o.append(f'<line x1="{L-5}" y1="{py(v):.1f}" x2="{L}" y2="{py(v):.1f}" stroke="black"/>')
        o.append(f'<text x="{L-8}" y="{py(v)+4:.1f}" text-anchor="end">{v:g}</text>')
        v += ystep
    o.append(f'<text x="{(L+W-R)/2}" y="{H-15}" text-anchor="middle">{xlabel}</text>')
    o.append(f'<text x="18" y="{(T+H-B)/2}" text-anchor="middle" transform="rotate(-90 18 {(T+H-B)/2})">{ylabel}</text>')
    for i, (label, sx, sy, colour, dashed) in enumerate(series):
        pts = " ".join(f"{px(a):.1f},{py(b):.1f}" for a, b in zip(sx, sy) if (a > 0 or not xlog))
        dash = ' stroke-dasharray="6,4"' if dashed else ""
        o.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="1.8"{dash}/>')
        ly = T + 18 + 16 * i
        o.append(f'<line x1="{L+12}" y1="{ly}" x2="{L+40}" y2="{ly}" stroke="{colour}" stroke-width="1.8"{dash}/>')
        o.append(f'<text x="{L+46}" y="{ly+4}">{label}</text>')
    o.append("</svg>")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(o) + "\n")
    os.replace(path + ".tmp", path)


def main():
    out_md = sys.argv[1]
    runs = [analyse(*a.split("=", 1)) for a in sys.argv[2:]]
    docdir = os.path.dirname(out_md)
    ref_y, ref_u = mkm()
    keep = [i for i, v in enumerate(ref_y) if v >= 0.5]
    series = [("MKM DNS, Re_tau = 178", [ref_y[i] for i in keep], [ref_u[i] for i in keep], "black", False)]
    for i, r in enumerate(runs):
        series.append((f"{r['label']} {r['grid']}", r["y_plus"], r["U"], COLOURS[i % len(COLOURS)], True))
    svg_plot(os.path.join(docdir, "channel-uplus.svg"), series, "y+", "U+", xlog=True,
             title="Channel Re_tau = 180: mean velocity")
    svg_plot(os.path.join(docdir, "channel-error.svg"),
             [(f"{r['label']} {r['grid']}", r["y_plus"], [100 * e for e in r["err"]], COLOURS[i % len(COLOURS)], False)
              for i, r in enumerate(runs)], "y+", "|U+ - MKM| / MKM, %", xlog=True, title="Error of U+ against MKM")
    svg_plot(os.path.join(docdir, "channel-energy.svg"),
             [(f"{r['label']} {r['grid']}", r["t"], r["ke"], COLOURS[i % len(COLOURS)], False) for i, r in enumerate(runs)],
             "t u_tau / h", "volume mean |u|^2/2 (u_tau^2)", title="Transition and statistically steady state")
    L = []
    L.append("# Turbulent channel at Re_tau = 180 (Vreman and dynamic Vreman LES) against Moser, Kim & Mansour\n")
    L.append("Generated by `scripts/validation/channel.sh` (this page is overwritten by it). Case: "
             "`examples/validation/channel-retau180/case.toml` (2πh × 2h × πh, walls in y clustered with a tanh "
             "law, periodic x and z, body force u_τ²/h so that Re_τ = u_τh/ν = 180 exactly in a statistically "
             "steady state; initial condition: Reichardt's mean profile with near-wall streaks, streamwise vortices "
             "and seeded noise). Reference: Moser, Kim & Mansour, Phys. Fluids 11 (1999) 943, DNS at Re_τ = 178.12 "
             "(`../shared/data/channel-retau180/chan180.means`). U+ = U/u_τ with the nominal u_τ = 1 (the driving "
             "force); y+ from the nearer wall; the LES profile is folded about the centre line. Statistics: running "
             "time means of the cell-centred fields, averaged over x and z (`statistics/profile_y.csv`).\n")
    L.append("| model | grid | t end (h/u_τ) | averaging (h/u_τ, samples) | u_τ from wall gradient | Re_τ obtained | "
             "U_b+ (MKM %.2f) | U_c+ (MKM 18.30) | max \\|U+ − MKM\\|/MKM | mean | max, scaled by measured u_τ | "
             "steps | CPU s (this run) | ns/cell/step (CPU) | status |" % mkm_bulk())
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in runs:
        cpu = r["cpu_s"]
        nsc = 1e9 * cpu / (r["cells"] * r["run_steps"]) if r["cells"] and r["run_steps"] and cpu == cpu else float("nan")
        L.append(f"| {r['label']} | {r['grid']} | {r['t_end']:.1f} | {r['T']:.1f}, {r['samples']} | {r['u_tau']:.4f} | "
                 f"{r['re_tau']:.1f} | {r['ub']:.2f} | {r['uc']:.2f} | {100*r['max_err']:.1f} % | {100*r['mean_err']:.1f} % | "
                 f"{100*r['max_err_scaled']:.1f} % | {r['steps']} ({r['run_steps']} this run) | {cpu:.0f} | {nsc:.0f} | {r['status']} |")
    verdict = "; ".join(f"{r['label']} ({r['grid']}): max {100*r['max_err']:.2f} % — {'met' if r['max_err'] <= 0.05 else 'not met'}"
                        for r in runs)
    L.append(f"\nIssue target: mean U+ within 5 % across the channel (the largest error over y+ in the table below). {verdict}.\n")
    L.append("![U+ against MKM](channel-uplus.svg)\n")
    L.append("![error of U+](channel-error.svg)\n")
    L.append("![kinetic energy history](channel-energy.svg)\n")
    L.append("## Error across the channel\n")
    L.append("| y+ | MKM U+ | " + " | ".join(f"{r['label']} U+ (err)" for r in runs) + " |")
    L.append("|---|---|" + "---|" * len(runs))
    for j in range(len(runs[0]["y_plus"])):
        cells = [f"{r['U'][j]:.2f} ({100*r['signed_err'][j]:+.1f} %)".replace("-", "−") if j < len(r["U"]) else "" for r in runs]
        L.append(f"| {runs[0]['y_plus'][j]:.1f} | {runs[0]['ref'][j]:.2f} | " + " | ".join(cells) + " |")
    L.append("\n## How this was run, and the coarse test\n")
    L.append("* Regenerate: `scripts/validation/channel.sh build /tmp/fast-channel-validation` (or `ninja -C build "
             "bench-validation-channel` with `-DFAST_BUILD_BENCH=ON`). On 64 × 48 × 64: "
             "(1) Vreman from the initial condition to t = 70 h/u_τ, averages over 30–70; (2) from its t = 70 "
             "field, Vreman on to t = 110 with averages over 72–110 and (3) dynamic Vreman to t = 105 with "
             "averages over 80–105. On 96 × 48 × 96: (4) Vreman from the initial condition to t = 40, then from "
             "that field Vreman and dynamic Vreman to t = 80, both averaged over 45–80. Continuations run two at "
             "once, one thread each; a restart whose `statistics.start_s` is after the checkpoint drops the copied "
             "averages; `CHANNEL_SET` adds `--set` options; `CHANNEL_RESTART=1` continues interrupted runs; "
             "`CHANNEL_FINE=0` skips the finer grid. This page and the SVGs are rewritten by "
             "`scripts/validation/channel_report.py`.")
    L.append("* Grids: 64 × 48 × 64 (Δx+ = 17.7, Δz+ = 8.8) and 96 × 48 × 96 (Δx+ = 11.8, Δz+ = 5.9), both with "
             "48 tanh-clustered cells in y, the first 2.1 wall units high. The earlier 32 × 48 × 32 (Δx+ = 35, "
             "Δz+ = 18) gave U+ 10.7 % (Vreman) and 10.6 % (dynamic) above MKM at y+ 40–50, U_b+ 16.95: too "
             "coarse in x and z for the near-wall streaks. The error is largest in the buffer and log layers "
             "(y+ 25–60). It falls with the grid (Vreman 5.0–5.8 % → 3.4 %, dynamic Vreman 4.4 % → 4.0 % from "
             "64 × 48 × 64 to 96 × 48 × 96). The dynamic coefficient (C ≈ 0.054 against the fixed 0.07) helps "
             "on the coarser grid but not on the finer one.")
    L.append("* The dynamic model from the initial condition does not trip at these resolutions: on the "
             "transitional field the global coefficient of You & Moin's procedure lies between 0.10 and 0.41 in the "
             "first 12 h/u_τ (history.csv `sgs_coefficient`, 32 × 48 × 32; Vreman's fixed c is 0.07), the "
             "eddy viscosity damps the streaks and the flow relaminarizes (kinetic energy 127 → 252, the bulk "
             "accelerating almost freely). On the developed field the same procedure gives C ≈ 0.054–0.058 "
             "(64 × 48 × 64). So the dynamic run starts from the developed Vreman field, as LES practice does.")
    L.append("* u_τ is measured from the mean wall gradient of the first cell (y+ ≈ 1), both walls; Re_τ = u_τh/ν. "
             "In a statistically steady state the driving force fixes u_τ = 1 exactly, so a u_τ ≠ 1 means the "
             "average is not yet stationary (the bulk velocity still drifts) or the first cell under-resolves the "
             "wall gradient.")
    L.append("* CPU s: user + system time of the whole run (`/usr/bin/time -v`), on the shared 2-core machine "
             "with other jobs running; wall times are not meaningful there.")
    L.append("* The validation test `tests/flow/validation_channel.cpp` (label validation) runs the same case on "
             "16 × 32 × 16 to t = 45 h/u_τ with averages over 20–45 and checks the mean momentum balance, u_τ "
             "and the sublayer U+; its numbers are in the `channel` records of docs/validation.md.")
    if os.environ.get("CHANNEL_NOTE"):
        L.append("* " + os.environ["CHANNEL_NOTE"])
    with open(out_md + ".tmp", "w") as f:
        f.write("\n".join(L) + "\n")
    os.replace(out_md + ".tmp", out_md)
    for r in runs:
        print(f"{r['label']}: u_tau {r['u_tau']:.4f}, Re_tau {r['re_tau']:.1f}, Ub {r['ub']:.2f}, "
              f"max U+ err {100*r['max_err']:.1f} %, mean {100*r['mean_err']:.1f} %")


if __name__ == "__main__":
    main()
