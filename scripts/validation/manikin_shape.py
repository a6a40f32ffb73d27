#!/usr/bin/env python3
"""The manikin's shape against measured people: held-out ANSUR II subjects.

For every subject held out of the regression fit (src/manikin/data/ansur2_holdout.csv, chosen by a
fixed rule in scripts/anthropometry/fit_ansur.py before any comparison), build the manikin from the
subject's stature, mass and sex alone and measure its surface as the survey measured the person
(`fast manikin measure --json`, src/manikin/measure.hpp). Per measurement and sex, report

  mesh:        mean and RMS of (surface value - subject's own value)
  regression:  mean and RMS of (regression prediction - subject's own value) on the same subjects,
               the best a stature-and-mass model can do

and write docs/validation/manikin_shape.md with an SVG of the mean errors in units of the
regression's RMS error. --check exits 1 when a mesh mean error exceeds the regression's RMS error.

Usage (project root):  python3 scripts/validation/manikin_shape.py --fast build/bin/fast [--check]
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys

FILES = {"male": "ANSUR_II_MALE_Public.csv", "female": "ANSUR_II_FEMALE_Public.csv"}

# Known to be outside, with the reason; --check does not fail on these (they are listed in the doc).
KNOWN = {}


def read_csv(path, comment=True):
    with open(path, newline="", encoding="latin-1") as f:
        lines = [l for l in f if not (comment and l.startswith("#"))]
    return [{k.strip().lower(): v for k, v in r.items() if k is not None} for r in csv.DictReader(lines)]


def measure(fast, sex, stature_m, mass_kg, resolution):
    out = subprocess.run([fast, "manikin", "measure", "--stature", "%.4f" % stature_m, "--mass", "%.2f" % mass_kg,
                          "--sex", sex, "--resolution", str(resolution), "--json"],
                         check=True, capture_output=True, text=True).stdout
    return {m["name"]: m["surface_m"] for m in json.loads(out)["measurements"]}


def stats(errors):
    n = len(errors)
    mean = sum(errors) / n
    return mean, math.sqrt(sum(e * e for e in errors) / n)


def svg_chart(rows, path):
    """Horizontal bars: mesh mean error / regression RMS error, per measurement, men and women."""
    names = sorted({r["name"] for r in rows}, key=lambda n: [r["name"] for r in rows].index(n))
    w, row_h, left, scale = 760, 22, 230, 120  # scale: px per unit of RMS error
    h = 60 + row_h * len(names)
    cx = left + 2.5 * scale
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">' % (w, h),
           '<text x="10" y="18">mean error of the manikin surface, in units of the regression\'s RMS error (|x| &lt; 1: within)</text>']
    for k in (-2, -1, 0, 1, 2):
        x = cx + k * scale
        out.append('<line x1="%.1f" y1="30" x2="%.1f" y2="%d" stroke="%s"/>' % (x, x, h - 20, "#000" if k == 0 else "#bbb"))
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%+d</text>' % (x, h - 6, k))
    for i, n in enumerate(names):
        y = 36 + row_h * i
        out.append('<text x="10" y="%d">%s</text>' % (y + 13, n))
        for j, (sex, colour) in enumerate((("male", "#3569a8"), ("female", "#c0504d"))):
            r = next((r for r in rows if r["name"] == n and r["sex"] == sex), None)
            if r is None:
                continue
            v = max(-2.4, min(2.4, r["mesh_mean"] / r["reg_rms"]))
            x0, x1 = sorted((cx, cx + v * scale))
            out.append('<rect x="%.1f" y="%d" width="%.1f" height="8" fill="%s"/>' % (x0, y + 2 + 9 * j, max(x1 - x0, 1), colour))
    out.append('<text x="%d" y="18" fill="#3569a8">men</text><text x="%d" y="18" fill="#c0504d">women</text>' % (w - 110, w - 70))
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fast", default="build/bin/fast")
    ap.add_argument("--data", default="../shared/data/ansur2")
    ap.add_argument("--holdout", default="src/manikin/data/ansur2_holdout.csv")
    ap.add_argument("--regressions", default="src/manikin/data/ansur2_regressions.csv")
    ap.add_argument("--resolution", type=int, default=48)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--doc", default="docs/validation/manikin_shape.md")
    ap.add_argument("--check", action="store_true", help="exit 1 when a mesh mean error exceeds the regression RMS error")
    args = ap.parse_args()
    if not os.path.isdir(args.data):
        print("reference data %s not found: skipped" % args.data)
        return 0

    held = {}
    for r in read_csv(args.holdout):
        held.setdefault(r["sex"], set()).add(r["subjectid"])
    reg = {(r["sex"], r["measurement"]): r for r in read_csv(args.regressions)}
    subjects = []  # (sex, row)
    for sex, file in FILES.items():
        subjects += [(sex, r) for r in read_csv(os.path.join(args.data, file), comment=False) if r["subjectid"] in held.get(sex, ())]

    def job(item):
        sex, r = item
        return measure(args.fast, sex, float(r["stature"]) / 1000, float(r["weightkg"]) / 10, args.resolution)

    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        measured = []
        for i, m in enumerate(pool.map(job, subjects)):
            measured.append(m)
            if (i + 1) % 50 == 0:
                print("  %d / %d subjects measured" % (i + 1, len(subjects)), file=sys.stderr)

    names = list(measured[0].keys())
    rows = []
    for sex in FILES:
        for name in names:
            c = reg[(sex, name)]
            mesh_err, reg_err = [], []
            for (s, r), m in zip(subjects, measured):
                if s != sex:
                    continue
                truth = float(r[name])
                pred = float(c["intercept_mm"]) + float(c["per_stature"]) * float(r["stature"]) + \
                    float(c["per_mass_mm_per_kg"]) * float(r["weightkg"]) / 10
                mesh_err.append(1000 * m[name] - truth)
                reg_err.append(pred - truth)
            mm, mr = stats(mesh_err)
            rm, rr = stats(reg_err)
            rows.append({"sex": sex, "name": name, "n": len(mesh_err), "mesh_mean": mm, "mesh_rms": mr, "reg_mean": rm,
                         "reg_rms": rr, "fit_rmse": float(c["rmse_mm"])})

    svg = os.path.splitext(args.doc)[0] + ".svg"
    svg_chart(rows, svg)
    n_m = sum(1 for s, _ in subjects if s == "male")
    n_f = len(subjects) - n_m
    lines = [
        "# The manikin's shape against held-out ANSUR II subjects",
        "",
        "Generated by `python3 scripts/validation/manikin_shape.py --fast build/bin/fast` (do not edit by hand).",
        "",
        "%d men and %d women of the ANSUR II public data (every 20th subject of each file, held out of the" % (n_m, n_f),
        "regression fit by `scripts/anthropometry/fit_ansur.py` before any comparison). For each subject the manikin is",
        "built from stature, mass and sex alone (resolution %d) and its surface measured as the survey measured the" % args.resolution,
        "person (`fast manikin measure`, definitions in `src/manikin/measure.hpp`). Errors in mm, value minus the",
        "subject's own measurement. *Regression* is the stature-and-mass prediction the shape is built from, on the",
        "same subjects: the best a model with these two inputs can do. *fit RMSE* is the regression's RMS residual",
        "over the fitted subjects. The mesh is within when |mesh mean| <= regression RMS.",
        "",
        "![mean errors](manikin_shape.svg)",
        "",
        "| sex | measurement | n | mesh mean | mesh RMS | regression mean | regression RMS | fit RMSE | within |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    bad, known = [], []
    for r in rows:
        ok = abs(r["mesh_mean"]) <= r["reg_rms"]
        if not ok and r["name"] in KNOWN:
            known.append("%s %s: mesh mean %+.1f mm, regression RMS %.1f mm" % (r["sex"], r["name"], r["mesh_mean"], r["reg_rms"]))
        elif not ok:
            bad.append("%s %s: mesh mean %+.1f mm, regression RMS %.1f mm" % (r["sex"], r["name"], r["mesh_mean"], r["reg_rms"]))
        lines.append("| %s | %s | %d | %+.1f | %.1f | %+.1f | %.1f | %.1f | %s |" % (
            r["sex"], r["name"], r["n"], r["mesh_mean"], r["mesh_rms"], r["reg_mean"], r["reg_rms"], r["fit_rmse"],
            "yes" if ok else ("**no** (known)" if r["name"] in KNOWN else "**no**")))
    lines += ["", "Biceps: the manikin's arm is relaxed, the survey's flexed; the surface girth is divided by",
              "`kArmRelaxedOverFlexed` = 0.9 (`src/manikin/body_shape.hpp`) before the comparison.", ""]
    if known:
        lines += ["Known to be outside:", ""] + ["- %s: %s." % (n, why) for n, why in KNOWN.items()] + [""]
    with open(args.doc, "w") as f:
        f.write("\n".join(lines))
    for r in rows:
        print("%-6s %-28s mesh %+7.1f / %6.1f   regression %+6.1f / %6.1f mm" % (
            r["sex"], r["name"], r["mesh_mean"], r["mesh_rms"], r["reg_mean"], r["reg_rms"]))
    if known:
        print("outside, known (see KNOWN):\n  " + "\n  ".join(known), file=sys.stderr)
    if bad:
        print("outside the regression's RMS error:\n  " + "\n  ".join(bad), file=sys.stderr)
        if args.check:
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
