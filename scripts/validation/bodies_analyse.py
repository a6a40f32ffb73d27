#!/usr/bin/env python3
"""Analyse the flow-past-bodies validation runs of scripts/validation/bodies.sh and write
docs/validation/bodies.md with SVG plots (pure Python: numpy is not required).

  bodies_analyse.py OUT_DIR DOC_DIR

OUT_DIR holds one folder per run, <case>-<cells per D> (fast-flow output: summary.json, forces.csv,
probes/wake_centreline.csv) and <case>-<cells per D>.time (/usr/bin/time: user, system, wall s).

Per run, over the averaging window t >= start_fraction * t_end (per case, below):
  C_d   mean of F_x / (rho U^2 A / 2); A = pi D^2 / 4 (sphere), D * span (cylinder); rho = U = D = 1
  C_l   cylinder: rms of C_y (the lift oscillates about zero); sphere: |mean (C_y, C_z)| (the wake at
        Re 300 picks its symmetry plane at random, Johnson & Patel give the mean lift in that plane)
  St    f D / U, f the peak of the periodogram of the lift (cylinder: C_y; sphere: the lift component
        along the mean lift direction), Hann window, de-meaned, resampled uniformly, refined by a
        parabola through the three highest bins
  L_r   recirculation length behind the body: distance from the rear point / base to the first
        zero crossing (negative to positive) of the time-mean streamwise velocity on the wake centreline
  SE    standard error of the mean of C_d by 10 batch means
Grid convergence (Richardson, Roache's form): with three resolutions h1 < h2 < h3 the observed order
p solves (f3 - f2)/(f2 - f1) = (r32^p - 1)/(r21^p - 1) * r21^p, and f_ext = f1 + (f1 - f2)/(r21^p - 1);
when the differences change sign (oscillatory convergence, common with stair-step bodies) or only two
resolutions exist, the extrapolation uses p = 1 (the order of a stair-step boundary) and is labelled so.
"""
import csv
import json
import math
import os
import re
import sys

# Published references (docs: references.md) and per-case settings.
CASES = {
    "sphere-re100": {
        "body": "sphere", "area": math.pi / 4, "start_fraction": 0.6, "shedding": False,
        "ref": {"C_d": (1.087, "Johnson & Patel, JFM 378 (1999); Fornberg 1988: 1.085"),
                "L_r": (0.88, "Johnson & Patel 1999")},
        "target": ("C_d", 0.05),
    },
    "sphere-re300": {
        "body": "sphere", "area": math.pi / 4, "start_fraction": 0.6, "shedding": True,
        "ref": {"C_d": (0.656, "Johnson & Patel 1999"), "St": (0.137, "Johnson & Patel 1999"),
                "C_l": (0.069, "Johnson & Patel 1999")},
        "target": ("C_d", 0.05),
    },
    "cylinder-re100": {
        "body": "cylinder", "area": 1.0, "start_fraction": 0.47, "shedding": True,
        "ref": {"C_d": (1.34, "2-D DNS 1.33-1.35 (Park, Kwon & Choi 1998)"),
                "St": (0.165, "2-D DNS 0.164-0.166; Williamson 1996: 0.164"),
                "C_l": (0.23, "rms; 2-D DNS amplitude ~0.33 (Park, Kwon & Choi 1998)")},
        "target": ("St", 0.03),
    },
    "cylinder-re3900": {
        "body": "cylinder", "area": math.pi, "start_fraction": 0.4, "shedding": True,
        "ref": {"C_d": (1.015, "0.99-1.04: Kravchenko & Moin, Phys. Fluids 12 (2000); Norberg (exp.)"),
                "St": (0.21, "0.208-0.215: Parnaudeau et al., Phys. Fluids 20 (2008); Lourenco & Shih"),
                "L_r": (1.455, "1.35-1.56: Kravchenko & Moin 2000; Parnaudeau et al. 2008")},
        "target": None,
    },
}


def read_csv(path):
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        cols = {h: [] for h in head}
        for row in r:
            for h, v in zip(head, row):
                cols[h].append(float(v))
    return cols


def uniform(t, y):
    """Linear resampling at the median step."""
    steps = sorted(b - a for a, b in zip(t, t[1:]))
    dt = steps[len(steps) // 2]
    n = int((t[-1] - t[0]) / dt) + 1
    out, j = [], 0
    for i in range(n):
        ti = t[0] + i * dt
        while j + 2 < len(t) and t[j + 1] < ti:
            j += 1
        w = (ti - t[j]) / (t[j + 1] - t[j])
        out.append(y[j] + w * (y[j + 1] - y[j]))
    return dt, out


def dominant_frequency(t, y):
    """Peak of the Hann-windowed periodogram (DFT on a fine frequency grid up to 1 Hz), NaN when the
    window holds fewer than 2 periods of the peak."""
    if len(t) < 16:
        return float("nan")
    dt, u = uniform(t, y)
    # decimate to <= 4000 samples (the shedding frequencies are << the Nyquist frequency)
    k = max(1, len(u) // 4000)
    u = u[::k]
    dt *= k
    n = len(u)
    m = sum(u) / n
    w = [0.5 - 0.5 * math.cos(2 * math.pi * i / (n - 1)) for i in range(n)]
    x = [(a - m) * b for a, b in zip(u, w)]
    T = n * dt
    df = 1.0 / (8 * T)  # 8x zero padding
    freqs = [df * i for i in range(1, int(1.0 / df))]
    power = []
    for f in freqs:
        c = s = 0.0
        om = 2 * math.pi * f * dt
        for i, v in enumerate(x):
            c += v * math.cos(om * i)
            s += v * math.sin(om * i)
        power.append(c * c + s * s)
    i = max(range(len(power)), key=power.__getitem__)
    f = freqs[i]
    if 0 < i < len(power) - 1:
        a, b, c = power[i - 1], power[i], power[i + 1]
        den = a - 2 * b + c
        if den != 0:
            f += 0.5 * (a - c) / den * df
    return f if f * T >= 2 else float("nan")


def batch_se(y, batches=10):
    n = len(y) // batches
    if n < 1:
        return float("nan")
    y = y[len(y) - n * batches:]
    means = [sum(y[i * n:(i + 1) * n]) / n for i in range(batches)]
    mu = sum(means) / batches
    return math.sqrt(sum((b - mu) ** 2 for b in means) / (batches - 1) / batches)


def recirculation_length(path, t0):
    p = read_csv(path)
    first = p["step"][0]
    x = [xi for s, xi in zip(p["step"], p["x"]) if s == first]
    n = len(x)
    s = [0.0] * n
    c = [0] * n
    for i, (ti, ui) in enumerate(zip(p["t"], p["u"])):
        if ti >= t0:
            s[i % n] += ui
            c[i % n] += 1
    u = [a / b if b else float("nan") for a, b in zip(s, c)]
    # the first probe points can lie in the stair-step cells of the body (u ~ 0, either sign): the
    # reverse flow must begin within a quarter diameter of the rear point / base
    start = next((k for k in range(n) if x[k] - x[0] <= 0.25 and u[k] < -1e-3), None)
    if start is None:
        return float("nan"), x, u
    for k in range(start, n - 1):
        if u[k] < 0 <= u[k + 1]:
            return x[k] - u[k] * (x[k + 1] - x[k]) / (u[k + 1] - u[k]) - x[0], x, u
    return float("nan"), x, u


def analyse_run(out, name, res):
    d = os.path.join(out, f"{name}-{res}")
    cfg = CASES[name]
    summ = json.load(open(os.path.join(d, "summary.json")))
    r = {"case": name, "res": float(res), "status": summ.get("status"), "cells": summ.get("cells"),
         "steps": summ.get("steps"), "t_end": summ.get("t_s"), "wall_s": summ.get("wall_s")}
    tf = d + ".time"
    if os.path.exists(tf):
        u, s, w = (float(v) for v in open(tf).read().split()[-3:])
        r["cpu_s"] = u + s
    if not os.path.exists(os.path.join(d, "forces.csv")):
        return r
    f = read_csv(os.path.join(d, "forces.csv"))
    b = cfg["body"]
    # The run's last step is shortened to land on time.end_s; its force row is then dominated by a
    # part of the forcing that does not scale with the step (seen: C_d ~ 700 for a step of 1e-5 D/U),
    # so a final step shorter than half the one before is left out.
    if len(f["t"]) > 3 and f["t"][-1] - f["t"][-2] < 0.5 * (f["t"][-2] - f["t"][-3]):
        for k in f:
            f[k] = f[k][:-1]
        r["dropped_last_step"] = True
    t = f["t"]
    q = 0.5 * cfg["area"]
    cx = [v / q for v in f[b + "_Fx"]]
    cy = [v / q for v in f[b + "_Fy"]]
    cz = [v / q for v in f[b + "_Fz"]]
    t0 = cfg["start_fraction"] * t[-1]
    i0 = next(i for i, ti in enumerate(t) if ti >= t0)
    r["window"] = (t[i0], t[-1])
    r["history"] = (t[::max(1, len(t) // 1500)], cx[::max(1, len(t) // 1500)],
                    cy[::max(1, len(t) // 1500)], cz[::max(1, len(t) // 1500)])
    dt, ux = uniform(t[i0:], cx[i0:])
    r["C_d"] = sum(ux) / len(ux)
    r["C_d_se"] = batch_se(ux)
    r["C_d_std"] = math.sqrt(sum((v - r["C_d"]) ** 2 for v in ux) / max(1, len(ux) - 1))
    _, uy = uniform(t[i0:], cy[i0:])
    _, uz = uniform(t[i0:], cz[i0:])
    my, mz = sum(uy) / len(uy), sum(uz) / len(uz)
    if b == "cylinder":
        r["C_l"] = math.sqrt(sum((v - my) ** 2 for v in uy) / len(uy))  # rms
        lift = cy[i0:]
    else:
        r["C_l"] = math.hypot(my, mz)
        e = (my / r["C_l"], mz / r["C_l"]) if r["C_l"] > 0 else (1.0, 0.0)
        lift = [a * e[0] + c * e[1] for a, c in zip(cy[i0:], cz[i0:])]
    if cfg["shedding"]:
        r["St"] = dominant_frequency(t[i0:], lift)
    probe = os.path.join(d, "probes", "wake_centreline.csv")
    if os.path.exists(probe):
        r["L_r"], r["probe_x"], r["probe_u"] = recirculation_length(probe, t0)
    return r


def richardson(points):
    """points: [(h, f)] sorted fine to coarse. Returns (f_ext, p, label) or None."""
    pts = [(h, f) for h, f in points if f is not None and not math.isnan(f)]
    if len(pts) < 2:
        return None
    (h1, f1), (h2, f2) = pts[0], pts[1]
    r21 = h2 / h1
    if len(pts) >= 3:
        h3, f3 = pts[2]
        r32 = h3 / h2
        e21, e32 = f2 - f1, f3 - f2
        if e21 != 0 and e32 / e21 > 0:
            # fixed-point iteration for p with non-constant ratios (Celik et al. 2008)
            p = abs(math.log(abs(e32 / e21))) / math.log(r21)
            s = 1.0 if e32 / e21 > 0 else -1.0
            for _ in range(50):
                qp = math.log((r21 ** p - s) / (r32 ** p - s))
                p = abs(math.log(abs(e32 / e21)) + qp) / math.log(r21)
            if 0.3 < p < 4:
                return f1 + (f1 - f2) / (r21 ** p - 1), p, f"observed order p = {p:.2f}"
            label = f"monotone, but observed order {p:.1f} out of range; p = 1 assumed"
        else:
            # no extrapolation from an oscillating sequence (Celik et al. 2008): the spread of the
            # three grids is the uncertainty
            lo, hi = min(f1, f2, f3), max(f1, f2, f3)
            return math.nan, math.nan, f"oscillatory over 3 grids, no extrapolation: {lo:.4g}–{hi:.4g}"
    else:
        label = "2 grids; p = 1 assumed"
    return f1 + (f1 - f2) / (r21 - 1), 1.0, label


DOC_HEAD = """# Validation: flow past bodies (sphere, circular cylinder)

Issue 6, item 7 (without the channel): the immersed-body solver (`fast-flow` with `[[body]]`
sections, stair-step bodies, direct forcing, forces from the momentum the forcing absorbs) against
published flows past a sphere and a circular cylinder.
The sharp-interface method (`[immersed] method = "sharp"`) against this one at 8–32 cells/D:
[immersed-order.md](immersed-order.md).

Regenerate: `scripts/validation/bodies.sh [BUILD_DIR] [OUT_DIR]` from the project root, or
`ninja -C build bench-validation-bodies` in a build configured with `-DFAST_BUILD_BENCH=ON` (a
`HEAVY` prefix queues each run, e.g. behind a CPU-slot semaphore); the resolutions per case are the
`RES_<case>` variables of the script. The tables below are written by `scripts/validation/bodies_analyse.py`
from the runs' `forces.csv`, `summary.json` and `probes/wake_centreline.csv`. The coarse test is
`tests/flow/validation_bodies.cpp` (label `validation`, records in section `bodies`).

## Cases (`examples/validation/`)

All in units D = 1 m, U = 1 m/s, ρ = 1 kg/m³, so t is in D/U, forces divide by ½ρU²A with
A = πD²/4 (sphere) or D × span (cylinder), frequencies are Strouhal numbers f D / U.

| case | Re | body mesh | domain (D) | sides | grid near the body |
|---|---|---|---|---|---|
| sphere-re100 | 100 | `sphere.stl`, uv sphere 48 × 96 (9024 triangles) | x −6…16, y, z ±6 (blockage 0.55 %) | free slip | uniform box x −0.7…2, y, z ±0.7, growth 1.08, cells ≤ 0.5 D |
| sphere-re300 | 300 | same | same | free slip | box x −0.7…4; noise 0.05 U seeds the wake's symmetry breaking |
| cylinder-re100 | 100 | `cylinder.obj`, 256-sided prism spanning z (1024 triangles) | x −10…25, y ±25 (blockage 2 %), span 1 D, 1 cell | free slip, z periodic | box x −0.7…3, y ±1; noise 0.1 U seeds shedding |
| cylinder-re3900 | 3900 | same, span π D | x −10…20, y ±10 (blockage 5 %), span π D, 32 cells | free slip, z periodic | box x −0.7…3, y ±1; Vreman LES (c = 0.07) |

Inflow at x_min (uniform U), convective outflow at x_max. The meshes are written by
`bench/flow/bench_validation_meshes` (from `mesh::uv_sphere` and a prism tessellation). Each case
has a 201-point line probe on the wake centreline from the rear point / base (x = 0.5 D) to 5.5 D,
sampled every `output.probe_every` steps, for the mean recirculation length, and `forces.csv` gives
the drag and lateral forces every step (Strouhal number from the lift).

The grid's growth ratio limit is raised to 1.1 (`grid.growth_limit`), the growth used is 1.08.
`time.cfl` = 0.75 with `time.cfl_limit` = 1.7: the impulsive start doubles the speed near the body
in the first step, which took the Courant number to 1.52 at the default limit of 1.5.

## References

| case | quantity | value | source |
|---|---|---|---|
| sphere Re 100 | C_d | 1.087 (Fornberg 1.085) | Johnson & Patel, J. Fluid Mech. 378 (1999) 19 |
| sphere Re 100 | L_r / D (from the rear point) | ≈ 0.88 | Johnson & Patel 1999 |
| sphere Re 300 | C_d, St, C_l | 0.656, 0.137, 0.069 | Johnson & Patel 1999 |
| cylinder Re 100 | C_d, St | 1.33–1.35, 0.164–0.166 | 2-D DNS, e.g. Park, Kwon & Choi, KSME Int. J. 12 (1998); Williamson, Annu. Rev. Fluid Mech. 28 (1996) |
| cylinder Re 100 | C_l rms | ≈ 0.23 (amplitude ≈ 0.33) | Park, Kwon & Choi 1998 |
| cylinder Re 3900 | C_d | 1.04 (LES), 0.99 ± 0.05 (exp.) | Kravchenko & Moin, Phys. Fluids 12 (2000) 403; Norberg |
| cylinder Re 3900 | St | 0.208–0.215 | Parnaudeau et al., Phys. Fluids 20 (2008) 085101; Lourenço & Shih |
| cylinder Re 3900 | L_r / D (from the base) | 1.35–1.56 | Kravchenko & Moin 2000; Parnaudeau et al. 2008 |

## Method of evaluation

Averaging window t ≥ a fixed fraction of the run (sphere 0.6, cylinder Re 100 0.47, Re 3900 0.4 of
t_end). C_d: window mean; ± its standard error from 10 batch means. C_l: cylinder — rms of C_y;
sphere — magnitude of the mean lateral force coefficient (the Re 300 wake chooses its plane at
random). St: peak of the Hann-windowed periodogram of the lift (the sphere's lift projected on its
mean direction). L_r: first sign change of the time-mean u on the centreline probe. Grid convergence:
Richardson extrapolation with the observed order from three grids when the convergence is monotone
(p = 1 assumed, labelled, when the observed order is outside 0.3–4 or there are only two grids); an
oscillating sequence over three grids, as stair-step bodies often give, is not extrapolated: its
range is given instead (Celik et al., J. Fluids Eng. 130 (2008) 078001).
"""


DOC_TAIL = """
## Coarse tests (`tests/flow/validation_bodies.cpp`)

All four cases run in the test suite at coarse resolution (label `validation`), as fast-flow runs
them with `--set` overrides. Measured 2026-12-13 (2 threads, other runs on the machine):

| test | grid | value | reference | error | tolerance |
|---|---|---|---|---|---|
| sphere Re 100, C_d | 12.5 cells/D, domain x −4…10, y, z ±4 D (257k cells, 537 steps to t = 20) | 1.050 | 1.087 | −3.4 % | 6 % |
| sphere Re 100, L_r / D | same | 0.74 | 0.88 | −0.14 D | 0.2 D |
| cylinder Re 100, C_d | 12.5 cells/D, 1 spanwise cell (3192 steps to t = 110) | 1.364 | 1.34 | +1.8 % | 5 % |
| cylinder Re 100, St | same, lift over t = 70…110 | 0.169 | 0.165 | +2.6 % | 5 % |
| sphere Re 300, C_d | 10 cells/D, domain x −4…10, y, z ±4 D (200k cells, 1068 steps to t = 40), t = 25…40 | 0.675 | 0.656 | +2.9 % | 8 % |
| sphere Re 300, \\|C_l\\| | same (symmetry broken: > 0.01, growing toward 0.069) | 0.034 | 0.069 | — | (0.01, 0.1) |
| cylinder Re 3900 LES, C_d | 8 cells/D, 8 spanwise cells over π D (64.5k cells, 1333 steps to t = 50), MSER-5 window from t ≈ 23 | 1.017 | 0.99–1.04 | +0.2 % of 1.015 | 10 % |
| cylinder Re 3900 LES, St | same | 0.219 | 0.208–0.215 | +4.2 % of 0.21 | 10 % |

The Re 3900 coarse test checks that the LES sheds at the turbulent wake's frequency with its drag;
that 8 cells/D lands closer to the references than 16 cells/D (below) is not convergence — the
separation on a stair-step cylinder changes with the grid — so its tolerance is wide.

## Observations

* Sphere, Re 300: at 20 cells/D **C_d = 0.647, −1.3 % from Johnson & Patel's 0.656 (target met)**;
  the wake broke its axial symmetry (t ≈ 10–40 D/U) into the planar-symmetric state with a steady
  lateral force |C_l| = 0.062 (J&P 0.069, −10 %) and a weak periodic oscillation at St = 0.129
  (J&P 0.137, −6 %) whose amplitude (C_l std 0.0007) is far below the published shedding: the grid
  puts the flow just at the onset of shedding (Re ≈ 270–280 for the real sphere). At 12.5 cells/D
  the wake did not oscillate at all (C_d 0.619, −5.7 %). 20 cells/D: 1.22 M cells, 7015 steps to
  t = 150, 1124 s of CPU on one thread.
* Cylinder, Re 3900, Vreman LES, refined in all three directions at a fixed aspect (Δz = (π/2) h:
  8, 16, 24 cells/D with 16, 32, 48 cells over the span π D): **C_d = 1.141, 1.162, 1.211; St =
  0.219, 0.177, 0.204; L_r = 1.28, 1.59, 1.07 D** against 0.99–1.04, 0.208–0.215 and 1.35–1.56 D.
  Not grid-converged, and no extrapolation is possible: C_d rises with refinement (+19 % at 24
  cells/D), St and L_r oscillate. The references resolve the wall with ~1e-3 D (body-fitted) or
  ~D/50–D/100 Cartesian; here the stair-step surface is D/8–D/24, the laminar boundary layer (~D/√Re
  ≈ D/60 thick) is not resolved, and the steps are a roughness of height h (k/D = 0.04 at 24 cells/D),
  which moves separation and the shear-layer transition. The issue sets no target for this case; the
  table is its grid study. 24 cells/D: 1.17 M cells, 6746 steps to t = 80, 2360 s of CPU on one
  thread.
* Cylinder, Re 3900, the span not refined: at 32 cells/D with the case's 32 spanwise cells (Δz = π h,
  1.10 M cells, 9496 steps, 2791 CPU s) the wake stayed nearly two-dimensional: the lift amplitude
  grew through the run to C_l' = 0.76 (0.95 over t = 72–80), C_d = 1.41, L_r = 0.53 D, St = 0.183 —
  the signature of 2-D shedding. A likely cause (not tested further): with Δz ten times Δx, Vreman's
  eddy viscosity, built with Δ_m² per direction, is large wherever the flow varies along the span
  and damps the three-dimensional instability; the span's 10 cells per D also barely resolve the
  mode-B structures (λ ≈ 0.8–1 D). So bodies.sh now refines the span with the cross-section (2 res cells over π D); the
  8 cells/D run of the table above has 16 spanwise cells (it had 32 before: C_d 1.049, St 0.222,
  L_r 1.80). The two fixed-span runs are not in the table.
* Cylinder, Re 100, domain size: in the first domain (x −10…25 D, y ±25 D: 2 % blockage with
  free-slip sides) the Strouhal number was the same on all three grids, 0.1695–0.1702 at 16–32
  cells/D, 2.5–3.2 % above the 2-D DNS range 0.164–0.166 — not a resolution error. At 16 cells/D
  the same run in x −30…40 D, y ±75 D (0.67 % blockage) gives St = 0.1664 instead of 0.1699 and
  C_d = 1.308 instead of 1.347: blockage with free-slip sides raises both. The case now uses the
  larger domain (twice the cells, still cheap in 2-D); the table above is from it.
* Sphere, Re 100: C_d within 0.7 % of Johnson & Patel at 20 cells/D (−1.6 % at 16); the
  recirculation length is 7 % short at 20 cells/D (0.82 D vs 0.88 D) and grows with resolution:
  the stair-step rear surface sits up to half a cell from the true sphere, while L_r is measured
  from the analytic rear point.
* L_r is read from the wake-centreline probe: the first probe points can fall in the stair-step
  cells of the body (u ≈ 0), so the reverse flow is looked for within a quarter diameter of the rear
  point or base.
* Measured cost without a subgrid model: 115–130 ns/cell/step on one thread (CPU time of the
  sphere runs, machine shared).
* Stair-step bodies converge irregularly (the solid cell set jumps as the grid refines), so the
  Richardson estimates from two grids, or with p = 1 assumed, are indicative only.
"""


# ---------------------------------------------------------------- SVG plots (hand-written)
def svg_plot(path, series, xlabel, ylabel, title, points=False, hlines=(), ylim=None):
    W, H, L, R, T, B = 640, 360, 70, 20, 30, 50
    xs = [x for s in series for x in s[1]]
    ys = [y for s in series for y in s[2]] + [h[0] for h in hlines]
    ys = [y for y in ys if not math.isnan(y)]
    if not xs or not ys:
        return
    x0, x1 = min(xs), max(xs)
    y0, y1 = ylim if ylim else (min(ys), max(ys))
    if x1 == x0:
        x0, x1 = x0 - 1, x1 + 1
    pad = 0.05 * (y1 - y0 or 1)
    y0, y1 = y0 - pad, y1 + pad

    def X(x):
        return L + (x - x0) / (x1 - x0) * (W - L - R)

    def Y(y):  # values outside the range are drawn on its edge
        y = min(max(y, y0), y1)
        return H - B - (y - y0) / (y1 - y0) * (H - T - B)

    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"]
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{W / 2}" y="18" text-anchor="middle" font-size="14">{title}</text>',
         f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" stroke="black"/>']
    for k in range(6):
        xv = x0 + (x1 - x0) * k / 5
        yv = y0 + (y1 - y0) * k / 5
        o.append(f'<text x="{X(xv):.1f}" y="{H - B + 16}" text-anchor="middle">{xv:.3g}</text>')
        o.append(f'<text x="{L - 6}" y="{Y(yv) + 4:.1f}" text-anchor="end">{yv:.3g}</text>')
    o.append(f'<text x="{W / 2}" y="{H - 12}" text-anchor="middle">{xlabel}</text>')
    o.append(f'<text x="16" y="{H / 2}" text-anchor="middle" transform="rotate(-90 16 {H / 2})">{ylabel}</text>')
    for yv, lab in hlines:
        o.append(f'<line x1="{L}" x2="{W - R}" y1="{Y(yv):.1f}" y2="{Y(yv):.1f}" stroke="gray" stroke-dasharray="5,4"/>')
        o.append(f'<text x="{W - R - 4}" y="{Y(yv) - 4:.1f}" text-anchor="end" fill="gray">{lab}</text>')
    for n, (lab, sx, sy) in enumerate(series):
        c = colours[n % len(colours)]
        pts = " ".join(f"{X(a):.1f},{Y(b):.1f}" for a, b in zip(sx, sy) if not math.isnan(b))
        o.append(f'<polyline points="{pts}" fill="none" stroke="{c}" stroke-width="1.5"/>')
        if points:
            for a, b in zip(sx, sy):
                if not math.isnan(b):
                    o.append(f'<circle cx="{X(a):.1f}" cy="{Y(b):.1f}" r="3.5" fill="{c}"/>')
        o.append(f'<text x="{L + 10}" y="{T + 16 + 15 * n}" fill="{c}">{lab}</text>')
    o.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(o) + "\n")


def fmt(v, d=3):
    return "—" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{d}f}"


def main():
    out, doc_dir = sys.argv[1], sys.argv[2]
    img = os.path.join(doc_dir, "bodies")
    os.makedirs(img, exist_ok=True)
    runs = {}
    for e in sorted(os.listdir(out)):
        m = re.fullmatch(r"(sphere-re100|sphere-re300|cylinder-re100|cylinder-re3900)-([0-9.]+)", e)
        if m and os.path.exists(os.path.join(out, e, "summary.json")):
            runs.setdefault(m.group(1), []).append(analyse_run(out, m.group(1), m.group(2)))
    lines = []
    results = {}
    for name in CASES:
        if name not in runs:
            continue
        rs = sorted(runs[name], key=lambda r: -r["res"])  # fine to coarse
        cfg = CASES[name]
        lines += [f"### {name}", "",
                  "| cells/D | cells | steps | t end (D/U) | window | CPU s | status | C_d ± SE | C_l | St | L_r/D |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in rs:
            win = f"{r['window'][0]:.0f}–{r['window'][1]:.0f}" if "window" in r else "—"
            lines.append(f"| {r['res']:g} | {r['cells']} | {r['steps']} | {fmt(r.get('t_end'), 1)} | {win} | "
                         f"{fmt(r.get('cpu_s'), 0)} | {r['status']} | {fmt(r.get('C_d'))} ± {fmt(r.get('C_d_se'), 4)} | "
                         f"{fmt(r.get('C_l'))} | {fmt(r.get('St'), 4)} | {fmt(r.get('L_r'), 2)} |")
        lines.append("")
        lines += ["| quantity | reference | source | finest grid | error | Richardson estimate | error |",
                  "|---|---|---|---|---|---|---|"]
        done = [r for r in rs if r["status"] == "completed" and "C_d" in r]
        results[name] = {}
        for q, (ref, src) in cfg["ref"].items():
            pts = [(1.0 / r["res"], r.get(q)) for r in done]
            if not pts or pts[0][1] is None or math.isnan(pts[0][1]):
                lines.append(f"| {q} | {ref:g} | {src} | — | — | — | — |")
                continue
            fine = pts[0][1]
            rich = richardson(pts)
            err = 100 * (fine - ref) / ref
            rtxt = "—"
            rerr = "—"
            if rich and math.isnan(rich[0]):
                rtxt = rich[2]
            elif rich:
                rtxt = f"{rich[0]:.3f} ({rich[2]})"
                rerr = f"{100 * (rich[0] - ref) / ref:+.1f} %"
            lines.append(f"| {q} | {ref:g} | {src} | {fine:.4f} ({done[0]['res']:g}/D) | {err:+.1f} % | {rtxt} | {rerr} |")
            results[name][q] = {"value": fine, "res": done[0]["res"], "reference": ref, "error_pct": err,
                                "richardson": rich[0] if rich and not math.isnan(rich[0]) else None}
        if cfg["target"] and done:
            q, tol = cfg["target"]
            if q in results[name]:
                e = abs(results[name][q]["error_pct"])
                lines += ["", f"Target: {q} within {100 * tol:.0f} % at ≤ 40 cells/D — "
                              f"{'met' if e <= 100 * tol else 'NOT met'} on the finest grid run "
                              f"({done[0]['res']:g} cells/D: {e:.1f} %)."]
        lines.append("")
        # plots
        fin = done[0] if done else None
        if fin and "history" in fin:
            t, cx, cy, cz = fin["history"]
            series = [("C_d", t, cx), ("C_y", t, cy)]
            if cfg["body"] == "sphere":
                series.append(("C_z", t, cz))
            # the range leaves out the impulsive start (C_d ~ 10 in the first steps)
            late = [v for _, st, sv in series for ti, v in zip(st, sv) if ti >= 0.1 * t[-1]]
            late.append(cfg["ref"]["C_d"][0])
            svg_plot(os.path.join(img, f"{name}-forces.svg"), series, "t U / D", "coefficient",
                     f"{name}: force coefficients, {fin['res']:g} cells/D",
                     hlines=[(cfg["ref"]["C_d"][0], "reference C_d")], ylim=(min(late), max(late)))
            lines += [f"![{name} force history](bodies/{name}-forces.svg)", ""]
        if len(done) >= 2:
            svg_plot(os.path.join(img, f"{name}-cd-resolution.svg"),
                     [("C_d", [r["res"] for r in done][::-1], [r["C_d"] for r in done][::-1])],
                     "cells per diameter", "C_d", f"{name}: mean drag vs resolution", points=True,
                     hlines=[(cfg["ref"]["C_d"][0], "reference")])
            lines += [f"![{name} C_d vs resolution](bodies/{name}-cd-resolution.svg)", ""]
    with open(os.path.join(out, "bodies_results.json"), "w") as f:
        json.dump(results, f, indent=1)
    tables = "\n".join(lines)
    head = DOC_HEAD
    with open(os.path.join(doc_dir, "bodies.md"), "w") as f:
        f.write(head.rstrip() + "\n\n## Results (written by scripts/validation/bodies_analyse.py)\n\n" + tables + "\n" + DOC_TAIL)
    print(tables)


if __name__ == "__main__":
    main()
