#!/usr/bin/env python3
"""Fit the anthropometry regressions of the FAST digital manikin to the ANSUR II survey.

For each sex and each measurement the manikin's shape needs, fit by ordinary least squares

    measurement_mm = c0 + c_stature * stature_mm + c_mass * mass_kg

and write the coefficients with their fit quality (R^2, RMSE) and the survey's mean and standard
deviation of each measurement to a generated C++ table (src/manikin/ansur2_regressions.cpp) and a
CSV copy of the same numbers (src/manikin/data/ansur2_regressions.csv). Only these derived figures are
committed, not the survey data.

Held-out subjects: every HOLDOUT_EVERY-th subject of each file, in file order (the 20th, 40th, ...),
is left out of the fit and listed in src/manikin/data/ansur2_holdout.csv (subject ids only). The rule
was fixed before any comparison was made; scripts/validation/manikin_shape.py measures the manikins
of those subjects against their own measurements.

Source: ANSUR II public release (US Army Natick, 2012 anthropometric survey; 4,082 men, 1,986 women),
as mirrored in ../shared/data/ansur2 (mm; weightkg in 0.1 kg; latin-1).

Usage (from the project root):  python3 scripts/anthropometry/fit_ansur.py [--data ../shared/data/ansur2]
Pure Python 3 standard library (no numpy).
"""
import argparse
import csv
import math
import os

# The measurements the manikin uses (ANSUR II column names), in mm.
MEASUREMENTS = [
    "acromialheight", "axillaheight", "chestheight", "waistheightomphalion", "iliocristaleheight",
    "trochanterionheight", "crotchheight", "kneeheightmidpatella", "lateralfemoralepicondyleheight",
    "tibialheight", "lateralmalleolusheight", "cervicaleheight", "suprasternaleheight", "wristheight",
    "shoulderelbowlength", "radialestylionlength", "handlength", "handbreadth", "footlength",
    "footbreadthhorizontal", "headlength", "headbreadth", "headcircumference", "tragiontopofhead",
    "biacromialbreadth", "bideltoidbreadth", "chestbreadth", "chestdepth", "chestcircumference",
    "waistbreadth", "waistdepth", "waistcircumference", "hipbreadth", "buttockdepth",
    "buttockcircumference", "thighcircumference", "lowerthighcircumference", "calfcircumference",
    "anklecircumference", "bicepscircumferenceflexed", "forearmcircumferenceflexed",
    "wristcircumference", "neckcircumference", "neckcircumferencebase", "shouldercircumference",
    "lateralmalleolusheight", "buttockheight", "sittingheight", "forearmhandlength",
]

HOLDOUT_EVERY = 20


def read_survey(path):
    with open(path, newline="", encoding="latin-1") as f:
        reader = csv.DictReader(f)
        rows = []
        for r in reader:
            r = {k.strip().lower(): v for k, v in r.items() if k is not None}
            rows.append(r)
    return rows


def solve3(a, b):
    """Solve the 3x3 system a x = b by Gaussian elimination with partial pivoting."""
    m = [list(a[i]) + [b[i]] for i in range(3)]
    for c in range(3):
        p = max(range(c, 3), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(c + 1, 3):
            f = m[r][c] / m[c][c]
            for k in range(c, 4):
                m[r][k] -= f * m[c][k]
    x = [0.0, 0.0, 0.0]
    for r in (2, 1, 0):
        x[r] = (m[r][3] - sum(m[r][k] * x[k] for k in range(r + 1, 3))) / m[r][r]
    return x


def fit(stature, mass, y):
    """Least squares y ~ 1 + stature + mass, centred for conditioning. Returns (c0, cs, cm, r2, rmse)."""
    n = len(y)
    ms, mm, my = sum(stature) / n, sum(mass) / n, sum(y) / n
    s = [v - ms for v in stature]
    w = [v - mm for v in mass]
    t = [v - my for v in y]
    ss = sum(a * a for a in s)
    sw = sum(a * b for a, b in zip(s, w))
    wwv = sum(b * b for b in w)
    st = sum(a * c for a, c in zip(s, t))
    wt = sum(b * c for b, c in zip(w, t))
    det = ss * wwv - sw * sw
    cs = (st * wwv - wt * sw) / det
    cm = (wt * ss - st * sw) / det
    c0 = my - cs * ms - cm * mm
    sse = sum((c - cs * a - cm * b) ** 2 for a, b, c in zip(s, w, t))
    sst = sum(c * c for c in t)
    return c0, cs, cm, 1.0 - sse / sst, math.sqrt(sse / n)


def stats(v):
    n = len(v)
    m = sum(v) / n
    return m, math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default="../shared/data/ansur2")
    ap.add_argument("--cpp", default="src/manikin/ansur2_regressions.cpp")
    ap.add_argument("--csv", default="src/manikin/data/ansur2_regressions.csv")
    ap.add_argument("--holdout", default="src/manikin/data/ansur2_holdout.csv")
    ap.add_argument("--markdown", action="store_true", help="also print the fit table of docs/manikin.md")
    args = ap.parse_args()
    names = list(dict.fromkeys(MEASUREMENTS))
    table = []   # (sex, name, c0, cs, cm, r2, rmse, mean, sd, n)
    populations = []  # (sex, n, stature mean, sd, mass mean, sd)
    held_out = []  # (sex, subjectid)
    for sex, file in (("male", "ANSUR_II_MALE_Public.csv"), ("female", "ANSUR_II_FEMALE_Public.csv")):
        rows = read_survey(os.path.join(args.data, file))
        held_out += [(sex, r["subjectid"]) for i, r in enumerate(rows) if i % HOLDOUT_EVERY == HOLDOUT_EVERY - 1]
        rows = [r for i, r in enumerate(rows) if i % HOLDOUT_EVERY != HOLDOUT_EVERY - 1]
        stature = [float(r["stature"]) for r in rows]
        mass = [float(r["weightkg"]) / 10.0 for r in rows]  # survey stores 0.1 kg
        sm, ssd = stats(stature)
        mm, msd = stats(mass)
        populations.append((sex, len(rows), sm, ssd, mm, msd))
        for name in names:
            y = [float(r[name]) for r in rows]
            c0, cs, cm, r2, rmse = fit(stature, mass, y)
            ym, ysd = stats(y)
            table.append((sex, name, c0, cs, cm, r2, rmse, ym, ysd, len(rows)))

    os.makedirs(os.path.dirname(args.csv), exist_ok=True)
    with open(args.csv, "w", newline="") as f:
        f.write("# ANSUR II (US Army Natick 2012, public release) least-squares fits, generated by "
                "scripts/anthropometry/fit_ansur.py\n")
        f.write("# measurement_mm = intercept_mm + per_stature_mm * stature_mm + per_mass_kg * mass_kg\n")
        w = csv.writer(f)
        w.writerow(["sex", "measurement", "intercept_mm", "per_stature", "per_mass_mm_per_kg", "r2",
                    "rmse_mm", "mean_mm", "sd_mm", "n"])
        for r in table:
            w.writerow([r[0], r[1]] + ["%.6g" % v for v in r[2:9]] + [r[9]])

    with open(args.holdout, "w", newline="") as f:
        f.write("# ANSUR II subjects held out of the regression fit (every %dth of each file), "
                "generated by scripts/anthropometry/fit_ansur.py\n" % HOLDOUT_EVERY)
        w = csv.writer(f)
        w.writerow(["sex", "subjectid"])
        w.writerows(held_out)

    if args.markdown:
        print("| measurement | male: c0 mm, per mm stature, per kg | R² | RMSE mm | female: c0, per mm, per kg | R² | RMSE mm |")
        print("|---|---|---|---|---|---|---|")
        by = {(r[0], r[1]): r for r in table}
        for name in names:
            m, f = by[("male", name)], by[("female", name)]
            print("| %s | %.1f, %.4f, %.3f | %.3f | %.1f | %.1f, %.4f, %.3f | %.3f | %.1f |" % (
                name, m[2], m[3], m[4], m[5], m[6], f[2], f[3], f[4], f[5], f[6]))

    with open(args.cpp, "w") as f:
        f.write("// GENERATED by scripts/anthropometry/fit_ansur.py from the ANSUR II public data (US Army\n")
        f.write("// Natick, 2012; ../shared/data/ansur2). Do not edit; rerun the script.\n")
        f.write("// measurement_mm = intercept_mm + per_stature * stature_mm + per_mass * mass_kg;\n")
        f.write("// r2 and rmse_mm are the fit quality over the fitted subjects (the survey less every %dth\n"
                "// subject, held out for validation); mean_mm, sd_mm their distribution.\n" % HOLDOUT_EVERY)
        f.write('#include "manikin/ansur2_regressions.hpp"\n\nnamespace fast::manikin {\n\n')
        f.write("const std::vector<SurveyPopulation>& ansur2_populations() {\n")
        f.write("  static const std::vector<SurveyPopulation> p = {\n")
        for s in populations:
            f.write('      {Sex::%s, %d, %.6g, %.6g, %.6g, %.6g},\n' % s)
        f.write("  };\n  return p;\n}\n\n")
        f.write("const std::vector<Regression>& ansur2_regressions() {\n")
        f.write("  static const std::vector<Regression> r = {\n")
        for r in table:
            f.write('      {Sex::%s, "%s", %.9g, %.9g, %.9g, %.5f, %.4g, %.6g, %.5g, %d},\n' % r)
        f.write("  };\n  return r;\n}\n\n}  // namespace fast::manikin\n")


if __name__ == "__main__":
    main()
