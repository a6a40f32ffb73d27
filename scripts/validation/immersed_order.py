#!/usr/bin/env python3
"""Analyse the runs of scripts/validation/immersed_order.sh: for each method (stair-step, sharp) and
case (sphere Re 100, cylinder Re 100), C_d (and L_r or St) per resolution, the error against the
published value, the observed order of the C_d error, the sharp method's surface-integral
cross-check; writes OUT_DOCS/immersed-order.md and OUT_DOCS/immersed-order/*.svg.
    immersed_order.py RUNS_DIR DOCS_DIR
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bodies_analyse as ba  # noqa: E402

METHODS = ["stair_step", "sharp"]
CASES = ["sphere-re100", "cylinder-re100"]


def surface_cd(d, name, window):
    """Mean over the window of the pressure + viscous x-force of forces_surface.csv, as C_d."""
    path = os.path.join(d, "forces_surface.csv")
    if not os.path.exists(path):
        return None
    f = ba.read_csv(path)
    b = ba.CASES[name]["body"]
    q = 0.5 * ba.CASES[name]["area"]
    t = f["t"]
    v = [(p + c) / q for ti, p, c in zip(t, f[b + "_Fx_pressure"], f[b + "_Fx_viscous"])
         if window[0] <= ti <= window[1]]
    return sum(v) / len(v) if v else None


def runs(out, method, name):
    base = os.path.join(out, method)
    res = []
    if not os.path.isdir(base):
        return res
    for entry in os.listdir(base):
        if entry.startswith(name + "-") and os.path.exists(os.path.join(base, entry, "summary.json")):
            r = entry[len(name) + 1:]
            try:
                float(r)
            except ValueError:
                continue
            a = ba.analyse_run(base, name, r)
            if a.get("status") == "completed" and "C_d" in a:
                a["C_d_surface"] = surface_cd(os.path.join(base, entry), name, a["window"])
                res.append(a)
    return sorted(res, key=lambda a: a["res"])


def order_fit(points):
    """Least-squares slope of log|e| against log h over (res, e); None if fewer than 2."""
    pts = [(math.log(1.0 / r), math.log(abs(e))) for r, e in points if e != 0]
    if len(pts) < 2:
        return None
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sxx if sxx > 0 else None


def main():
    out, docs = sys.argv[1], sys.argv[2]
    os.makedirs(os.path.join(docs, "immersed-order"), exist_ok=True)
    lines = [
        "# Validation: order of convergence of the immersed-boundary methods",
        "",
        "Issue 16, item 2: the stair-step method (`[immersed] method = \"stair_step\"`, whole cells) and",
        "the sharp-interface method (`\"sharp\"`: interpolated direct forcing with ghost points,",
        "`src/flow/sharp_forcing.hpp`, docs/les.md) on the sphere and the cylinder at Re 100 of",
        "`examples/validation` (domains and grids in docs/validation/bodies.md), 8–32 cells per diameter.",
        "",
        "Regenerate: `scripts/validation/immersed_order.sh [BUILD_DIR] [OUT_DIR]` (about 25 minutes on",
        "2 cores); this page is written by `scripts/validation/immersed_order.py` from the runs.",
        "C_d: forcing integral, window mean as in docs/validation/bodies.md; for the sharp method also",
        "the pressure and viscous stress integrated over the triangles (the cross-check, C_d surface).",
        "Observed order: least-squares slope of log |C_d − reference| against log h over the grids",
        "(meaningless where the error changes sign, which the table shows).",
        "",
    ]
    plots = {}
    for name in CASES:
        cfg = ba.CASES[name]
        ref = cfg["ref"]["C_d"][0]
        second = "L_r" if name.startswith("sphere") else "St"
        lines += [f"## {name}", "", f"Reference C_d = {ref} ({cfg['ref']['C_d'][1]}); "
                  f"{second} = {cfg['ref'][second][0]} ({cfg['ref'][second][1]}).", ""]
        lines += [f"| method | cells/D | cells | CPU s | C_d | error | C_d surface | {second} |",
                  "|---|---|---|---|---|---|---|---|"]
        series = []
        for method in METHODS:
            rs = runs(out, method, name)
            for a in rs:
                err = (a["C_d"] - ref) / ref
                lines.append(f"| {method} | {a['res']:g} | {a.get('cells')} | {a.get('cpu_s', float('nan')):.0f} | "
                             f"{a['C_d']:.4f} | {100 * err:+.2f} % | {ba.fmt(a.get('C_d_surface'), 4)} | "
                             f"{ba.fmt(a.get(second), 3)} |")
            pts = [(a["res"], a["C_d"] - ref) for a in rs]
            p_all = order_fit(pts)
            p_fine = order_fit(pts[-3:]) if len(pts) >= 3 else None
            signs = {math.copysign(1, e) for _, e in pts if e != 0}
            rich = ba.richardson([(1.0 / a["res"], a["C_d"]) for a in reversed(rs)][:3]) if len(rs) >= 2 else None
            plots.setdefault(name, []).append(
                (method, [math.log10(r) for r, _ in pts], [math.log10(abs(e)) if e else float("nan") for _, e in pts]))
            series.append((method, [a["res"] for a in rs], [a["C_d"] for a in rs]))
            if rs:
                note = "errors of both signs" if len(signs) > 1 else "errors of one sign"
                lines.append(f"| {method} | order | all grids: {ba.fmt(p_all, 2)} | three finest: {ba.fmt(p_fine, 2)} | "
                             f"{note} | Richardson: {ba.fmt(rich[0] if rich else None, 4)} | "
                             f"{rich[2] if rich else '—'} | |")
        lines += ["", f"![{name} C_d against resolution](immersed-order/{name}-cd.svg)",
                  f"![{name} C_d error against resolution](immersed-order/{name}-error.svg)", ""]
        ba.svg_plot(os.path.join(docs, "immersed-order", f"{name}-cd.svg"), series, "cells per diameter", "C_d",
                    f"{name}: C_d of the two methods", points=True, hlines=[(ref, f"reference {ref}")])
        ba.svg_plot(os.path.join(docs, "immersed-order", f"{name}-error.svg"), plots[name],
                    "log10 cells per diameter", "log10 |C_d error|", f"{name}: error against the reference",
                    points=True)
    lines += [
        "## What the runs of 2026-12-18 show",
        "",
        "* Sphere: the sharp method is within 0.6 % of Johnson & Patel from 12 cells/D on (stair-step:",
        "  3.3 % at 12, 0.6–0.8 % at 24–32); from 12 cells/D its C_d moves by less than 0.4 %, below the",
        "  other errors of the case (domain blockage 0.55 %, averaging), so no order can be read off it;",
        "  the stair-step sequence is monotone to 24 and turns at 32. Issue 16's \"sharp at 16 as",
        "  accurate as stair-step at 32\" holds (0.02 % against 0.79 %).",
        "* Cylinder: the sharp method's C_d is 3–5 % below the 2-D DNS values and not monotone; the",
        "  stair-step one converges to 1.32 (1.7 % low at 32). The Strouhal number agrees (0.164–0.166",
        "  from 16 cells/D). A steady check at Re 40 (16 cells/D, same grid): sharp 1.526, stair-step",
        "  1.515 against 1.52 (Dennis & Chang 1970): the shortfall belongs to the shedding case and is",
        "  not understood yet.",
        "* Observed order ≥ 1.5 for the sharp method is shown where the reference is exact: plane",
        "  Poiseuille flow between off-grid walls (2.5, `flow_test_sharp_forcing`) and the Stokes",
        "  torque of a spinning sphere (2.1 from 8 to 12 cells/D, docs/validation/rates.md).",
        "* The surface integral (C_d surface) converges more slowly than the forcing integral and from",
        "  below: its viscous part needs the boundary layer resolved at the probes.",
        "",
    ]
    with open(os.path.join(docs, "immersed-order.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
