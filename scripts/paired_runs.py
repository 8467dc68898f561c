#!/usr/bin/env python3
"""Paired comparison of two `uam sweep` folders run on the same seeds (A against B).

`uam study` compares controllers; this compares anything two sweeps differ in (here the
estimator: the scene, and a copy with `[estimator] type = "px4-ekf2"`). Rows of A's and B's
`runs.csv` are paired by (seed, controller). Per metric it reports A's and B's means over the
pairs where both have a value, the mean paired difference B - A with a 95 % percentile
bootstrap confidence interval (10 000 resamples of the pairs, fixed RNG seed), and the
two-sided Wilcoxon signed-rank p (SciPy; zero differences dropped, `zero_method="wilcox"`).
Binary metrics (complete, held, placed) are 0/1 per run. Where the sweeps were run with
`--keep-runs`, the estimation figures of each run's `runs/<run_id>/summary.json`
(`estimation.rms_error`, the mean NEES, `valid_from_s`) are compared too.

Usage:
    python scripts/paired_runs.py A_DIR B_DIR --a-name eskf --b-name px4-ekf2 \
        --title "..." [--out report.md]

Needs numpy and scipy. Writes a Markdown report to --out (else stdout).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np
from scipy.stats import wilcoxon

# (column, label, unit, better): better is "lower" or "higher".
CSV_METRICS = [
    ("complete", "complete (share)", "", "higher"),
    ("held", "payload held (share)", "", "higher"),
    ("placed", "payload placed (share)", "", "higher"),
    ("placement_error_mm", "placement error", "mm", "lower"),
    ("rms_x", "body RMS x", "m", "lower"),
    ("rms_y", "body RMS y", "m", "lower"),
    ("rms_z", "body RMS z", "m", "lower"),
    ("tool_rms_position", "tool RMS position", "m", "lower"),
    ("tool_rms_orientation", "tool RMS orientation", "rad", "lower"),
]

# (path in summary.json's estimation block, label, unit, better)
EST_METRICS = [
    (("rms_error", "x"), "estimate RMS x", "m", "lower"),
    (("rms_error", "y"), "estimate RMS y", "m", "lower"),
    (("rms_error", "z"), "estimate RMS z", "m", "lower"),
    (("rms_error", "vx"), "estimate RMS vx", "m/s", "lower"),
    (("rms_error", "vy"), "estimate RMS vy", "m/s", "lower"),
    (("rms_error", "vz"), "estimate RMS vz", "m/s", "lower"),
    (("rms_error", "att_x"), "estimate RMS roll axis", "rad", "lower"),
    (("rms_error", "att_y"), "estimate RMS pitch axis", "rad", "lower"),
    (("rms_error", "att_z"), "estimate RMS yaw axis", "rad", "lower"),
    (("mean_nees_pos_vel",), "mean NEES pos/vel (6 dof)", "", "near 6"),
    (("mean_nees_attitude",), "mean NEES attitude (3 dof)", "", "near 3"),
    (("valid_from_s",), "valid from", "s", "lower"),
]

BINARY = {"complete", "held", "placed"}


def value(text: str, binary: bool) -> float | None:
    if text in ("", "null", "None"):
        return None
    if binary:
        return 1.0 if text == "true" else 0.0
    v = float(text)
    return v if math.isfinite(v) else None


def read_runs(folder: Path) -> dict[tuple[int, str], dict[str, str]]:
    with open(folder / "runs.csv", newline="") as f:
        return {(int(r["seed"]), r["controller"]): r for r in csv.DictReader(f)}


def estimation(folder: Path, run_id: str) -> dict | None:
    path = folder / "runs" / run_id / "summary.json"
    if not path.exists():
        return None
    return json.loads(path.read_text()).get("estimation")


def dig(block: dict | None, keys: tuple[str, ...]) -> float | None:
    v = block
    for k in keys:
        if not isinstance(v, dict) or v.get(k) is None:
            return None
        v = v[k]
    v = float(v)
    return v if math.isfinite(v) else None


def compare(a: np.ndarray, b: np.ndarray, rng: np.random.Generator) -> dict:
    d = b - a
    n = len(d)
    boots = rng.integers(0, n, size=(10_000, n))
    means = d[boots].mean(axis=1)
    lo, hi = np.percentile(means, [2.5, 97.5])
    if np.all(d == 0):
        p = 1.0
    else:
        p = float(wilcoxon(a, b, zero_method="wilcox").pvalue)
    return {"n": n, "a": a.mean(), "b": b.mean(), "d": d.mean(), "lo": lo, "hi": hi, "p": p}


def fmt(x: float) -> str:
    if x == 0:
        return "0"
    if abs(x) >= 100:
        return f"{x:.1f}"
    if abs(x) >= 1:
        return f"{x:.3f}"
    return f"{x:.4g}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--a-name", default="A")
    ap.add_argument("--b-name", default="B")
    ap.add_argument("--title", default="Paired comparison")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()

    ra, rb = read_runs(args.a), read_runs(args.b)
    keys = sorted(set(ra) & set(rb))
    if not keys:
        print("error: the two sweeps share no (seed, controller) pair", file=sys.stderr)
        return 2
    rng = np.random.default_rng(20251224)
    rows = []
    for col, label, unit, better in CSV_METRICS:
        pa, pb = [], []
        for k in keys:
            va = value(ra[k].get(col, ""), col in BINARY)
            vb = value(rb[k].get(col, ""), col in BINARY)
            if va is not None and vb is not None:
                pa.append(va)
                pb.append(vb)
        if pa:
            rows.append((label, unit, better, compare(np.array(pa), np.array(pb), rng)))
    ea = {k: estimation(args.a, ra[k]["run_id"]) for k in keys}
    eb = {k: estimation(args.b, rb[k]["run_id"]) for k in keys}
    for path, label, unit, better in EST_METRICS:
        pa, pb = [], []
        for k in keys:
            va, vb = dig(ea[k], path), dig(eb[k], path)
            if va is not None and vb is not None:
                pa.append(va)
                pb.append(vb)
        if pa:
            rows.append((label, unit, better, compare(np.array(pa), np.array(pb), rng)))

    out = [f"# {args.title}", ""]
    out.append(
        f"A = `{args.a_name}` ({args.a}), B = `{args.b_name}` ({args.b}); {len(keys)} pairs "
        f"(seed, controller). Means over the pairs where both runs have the metric (n); "
        f"difference B - A with a 95 % bootstrap CI (10 000 resamples); Wilcoxon signed-rank "
        f"p (two-sided). Written by `scripts/paired_runs.py`."
    )
    out.append("")
    out.append(
        f"| metric | unit | better | n | {args.a_name} | {args.b_name} | B - A | 95 % CI | Wilcoxon p |"
    )
    out.append("|---|---|---|---|---|---|---|---|---|")
    for label, unit, better, r in rows:
        out.append(
            f"| {label} | {unit} | {better} | {r['n']} | {fmt(r['a'])} | {fmt(r['b'])} | "
            f"{fmt(r['d'])} | [{fmt(r['lo'])}, {fmt(r['hi'])}] | {r['p']:.3g} |"
        )
    out.append("")
    text = "\n".join(out)
    if args.out:
        args.out.write_text(text)
    else:
        print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
