#!/usr/bin/env python3
"""The release of the payload on the place stand, in one figure (docs/studies.md, "The dropped
payloads").

    python3 scripts/plot_release.py OUT.png LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Each RUN_DIR is a `uam run` folder (or a `timeseries.csv`) of the paper scene, best logged at
1 kHz (`log_rate = 1000.0`). Panels, 54.95 s to 55.5 s: the payload's height and its x offset
from the place stand's centre (the stand's top edges dashed), the finger contact force and the
gripper opening, the total commanded rotor thrust, the tool's x and the wrist angle theta2.
Needs matplotlib (not a dependency of the project; not run by CI).
"""

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STAND = (1.0, 0.6, 0.4)  # place stand's top centre (m), scenes/paper.toml
STAND_HALF = 0.015  # half its width (m)
RELEASE = 55.0
WINDOW = (54.95, 55.5)


def read(path):
    p = Path(path)
    if p.is_dir():
        p = p / "timeseries.csv"
    cols = {}
    with open(p) as f:
        for row in csv.DictReader(f):
            t = float(row["time"])
            if not WINDOW[0] <= t <= WINDOW[1]:
                continue
            for k, v in row.items():
                cols.setdefault(k, []).append(float(v) if v else float("nan"))
    return cols


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out = sys.argv[1]
    runs = [a.split("=", 1) for a in sys.argv[2:]]
    fig, ax = plt.subplots(3, 2, figsize=(12, 10), sharex=True)
    for i, (label, path) in enumerate(runs):
        k = {"color": f"C{i}"}
        c = read(path)
        t = c["time"]
        thrust = [sum(x) for x in zip(c["F1"], c["F2"], c["F3"], c["F4"])]
        ax[0][0].plot(t, [1e3 * (z - STAND[2]) for z in c["payload_z"]], label=label, **k)
        ax[0][1].plot(t, [1e3 * (x - STAND[0]) for x in c["payload_x"]], label=label, **k)
        ax[1][0].plot(t, c["contact_force"], label=label, **k)
        ax[1][1].plot(t, [1e3 * g for g in c["gripper"]], label=label, **k)
        ax[2][0].plot(t, thrust, label=label, **k)
        ax[2][1].plot(t, [1e3 * (x - STAND[0]) for x in c["x_e"]], label=f"{label}: tool x", **k)
        ax[2][1].plot(t, [1e3 * th for th in c["theta2"]], ":", label=f"{label}: theta2 (mrad)", **k)
    ax[0][0].axhline(20.0, color="grey", ls="--", lw=0.8)
    ax[0][0].set_ylabel("payload centre above the stand top (mm)\n(20 mm: resting on it)")
    for e in (-STAND_HALF, STAND_HALF):
        ax[0][1].axhline(1e3 * e, color="grey", ls="--", lw=0.8)
    ax[0][1].set_ylabel("payload x - stand centre (mm)\n(dashed: the stand's top edges)")
    ax[1][0].set_ylabel("finger contact force (N)")
    ax[1][1].set_ylabel("gripper opening (mm)")
    ax[2][0].set_ylabel("total commanded rotor thrust (N)")
    ax[2][1].set_ylabel("tool x - stand centre (mm); theta2 (mrad)")
    for a in ax.flat:
        a.axvline(RELEASE, color="k", lw=0.8)
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    for a in ax[2]:
        a.set_xlabel("time (s); the gripper opens at 55 s")
    ax[0][0].set_ylim(-30, 40)
    ax[0][1].set_ylim(-40, 20)
    fig.suptitle("Release on the place stand, scenes/paper.toml, DOb-FLC (default gains), Rapier")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
