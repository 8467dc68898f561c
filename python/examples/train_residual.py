"""Trains a residual policy on top of DOb-FLC for a windy hover-and-hold, and tests it against
the baseline (the zero residual) on held-out seeds (docs/python.md, "A trained residual").

The task: the hover scene (``scenes/hover.toml``: hold the tool point still at 1 m for 5 s
under sensor noise and wind), with each episode's wind (mean 1-5 m/s, gusts 0.5-1.5 m/s, any
direction), body masses (+-10 %) and rotor thrust coefficients (+-5 %) drawn at random
(``randomize=``; the controller keeps the nominal model). The cost of an episode is the RMS of
the end effector's position error (mm) plus a tenth of the RMS of its attitude error (mrad),
both from the ground truth at every control period (the environment's reward weighs them so:
10 per m, 1 per rad; ``--attitude-weight``); an episode that diverges costs 1000. A cost of
the position alone (``--attitude-weight 0``) is gamed (docs/python.md): the policy trades the
attitude for it.

The policy is linear in 12 features computed from the observation (the noisy measurement and
the reference, as a controller sees them): a constant, the base position error (low-passed),
its integral, the base attitude error and the joint errors (low-passed), each scaled to about
one; the six residual actions are ``clip(W @ features, -1, 1)`` (``uam.VecEnv``'s residual
mode: 0.2 x half of each input's range), so ``W = 0`` is DOb-FLC exactly. ``W`` (72 numbers)
is found by CMA-ES (the ``cmaes`` package): each generation evaluates every candidate, the
distribution's mean and the baseline on the same fresh training episodes (common random
numbers), all in one ``uam.VecEnv`` stepped on one thread.

Held-out test: the baseline and the final mean policy on ``--eval-episodes`` seeds never used
in training, on the training engine (analytic) and on Rapier (the scene's own engine); paired
statistics of the per-seed difference (mean, 95 % CI, paired t-test, Wilcoxon signed-rank,
effect size d_z).

Needs ``cmaes``, ``scipy`` and ``matplotlib`` (``pip install "./python[examples]"``), which
``uam`` itself does not. Not part of CI. Run from the repository root:

    python python/examples/train_residual.py                 # the documented run (~25 min)
    python python/examples/train_residual.py --quick --out /tmp/r   # a check, < 1 min

Writes into ``--out`` (default ``docs/learning``): ``residual-hover-curve.csv`` (one row per
generation, written as it is computed), ``residual-hover.json`` (budget, seeds, policy,
held-out results), ``residual-hover.md`` and ``residual-hover.png`` (the learning curve).
Deterministic from ``--seed`` (one thread; the episodes are reproducible from their seeds).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import time
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np

import uam

SCENE = "scenes/hover.toml"
#: Each training episode's draws (``uam.VecEnv``'s ``randomize=``).
RANDOMIZE = {
    "wind.mean_speed": (1.0, 5.0),  # m/s
    "wind.gust_std": (0.5, 1.5),  # m/s
    "wind.direction": (-math.pi, math.pi),  # rad, added to the scene's
    "robot.mass_scale": (0.9, 1.1),
    "rotors.thrust_scale": (0.95, 1.05),
}
#: Cost of an episode that diverges.
DIVERGED_COST = 1000.0
#: Cost per mrad of attitude RMS, per mm of position RMS: the environment's reward weights
#: (``position_weight = 10`` per m, ``attitude_weight = 1`` per rad).
ATTITUDE_WEIGHT = 0.1
#: Training seeds are ``TRAIN_SEED_BASE + generation * episodes + j``; held-out ones are
#: ``EVAL_SEED_BASE + i``: disjoint while generations x episodes < 10^6.
TRAIN_SEED_BASE = 0
EVAL_SEED_BASE = 1_000_000

# Indices into the 37-number observation (AerialGraspEnv.OBSERVATION_NAMES).
_NAMES = list(uam.VecEnv.OBSERVATION_NAMES)
_MEAS_POS = [_NAMES.index(f"meas_{n}") for n in ("x", "y", "z")]
_MEAS_ATT = [_NAMES.index(f"meas_{n}") for n in ("psi", "theta", "phi")]
_MEAS_JOINT = [_NAMES.index(f"meas_{n}") for n in ("theta1", "theta2")]
_REF_POS = [_NAMES.index(f"ref_{n}") for n in ("x", "y", "z")]
_REF_ATT = [_NAMES.index(f"ref_{n}") for n in ("psi", "theta", "phi")]
_REF_JOINT = [_NAMES.index(f"ref_{n}") for n in ("theta1", "theta2")]

#: The features, in order, and the scale each is divided by (about its typical size).
FEATURES = (
    ["bias"]
    + [f"e_{n}" for n in ("x", "y", "z")]  # low-passed base position error, / 1 cm
    + [f"int_e_{n}" for n in ("x", "y", "z")]  # its integral, / 1 cm s, clipped to +-5
    + [f"e_{n}" for n in ("psi", "theta", "phi")]  # low-passed attitude error, / 0.05 rad
    + [f"e_{n}" for n in ("theta1", "theta2")]  # low-passed joint error, / 0.05 rad
)
N_FEATURES = len(FEATURES)
N_ACTIONS = 6
N_PARAMS = N_ACTIONS * N_FEATURES
#: Time constant of the features' low-pass filter (s): the measurements' noise is white.
LOWPASS_TAU = 0.05
FEATURE_CLIP = 5.0


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2.0 * np.pi) - np.pi


class Features:
    """The features of ``n`` copies, with their filters' and integrals' state (reset at an
    episode's start). ``update(obs)`` takes the ``(n, 37)`` observations and returns the
    ``(n, N_FEATURES)`` features; ``dt`` is the control period (s)."""

    def __init__(self, n: int, dt: float):
        self.dt = float(dt)
        self.alpha = min(1.0, self.dt / LOWPASS_TAU)
        self.lp = np.zeros((n, 8))  # position (3), attitude (3), joints (2) errors, filtered
        self.integral = np.zeros((n, 3))  # m s
        self.out = np.zeros((n, N_FEATURES))
        self.out[:, 0] = 1.0
        self.first = True

    def update(self, obs: np.ndarray) -> np.ndarray:
        o = obs.astype(np.float64)
        e = np.concatenate(
            [
                o[:, _MEAS_POS] - o[:, _REF_POS],
                _wrap(o[:, _MEAS_ATT] - o[:, _REF_ATT]),
                o[:, _MEAS_JOINT] - o[:, _REF_JOINT],
            ],
            axis=1,
        )
        if self.first:
            self.lp[:] = e
            self.first = False
        else:
            self.lp += self.alpha * (e - self.lp)
        self.integral += e[:, :3] * self.dt
        f = self.out
        f[:, 1:4] = self.lp[:, :3] / 0.01
        f[:, 4:7] = self.integral / 0.01
        f[:, 7:12] = self.lp[:, 3:] / 0.05
        np.clip(f[:, 1:], -FEATURE_CLIP, FEATURE_CLIP, out=f[:, 1:])
        return f


def actions(weights: np.ndarray, features: np.ndarray) -> np.ndarray:
    """``(n, 6)`` residual actions of ``n`` copies: ``clip(W_i @ f_i, -1, 1)`` with ``weights``
    ``(n, 6, N_FEATURES)``."""
    return np.clip(np.einsum("nij,nj->ni", weights, features), -1.0, 1.0)


class Evaluator:
    """Rolls out many linear policies, each on the same episodes, in one ``uam.VecEnv`` per
    batch size (one thread)."""

    def __init__(
        self,
        engine: str,
        duration: float,
        threads: int = 1,
        attitude_weight: float = ATTITUDE_WEIGHT,
    ):
        self.engine, self.duration, self.threads = engine, duration, threads
        self.attitude_weight = attitude_weight
        self._envs: Dict[int, uam.VecEnv] = {}
        self.steps = 0  # copy-steps simulated so far
        #: The last ``costs`` call's parts, ``(K, E)`` each: ``position_mm`` and
        #: ``attitude_mrad`` (RMS over the episode, NaN where it diverged).
        self.parts: Dict[str, np.ndarray] = {}

    def _env(self, n: int) -> uam.VecEnv:
        if n not in self._envs:
            self._envs[n] = uam.VecEnv(
                SCENE,
                n,
                "residual",
                threads=self.threads,
                copy=False,
                randomize=RANDOMIZE,
                engine=self.engine,
                duration=self.duration,
            )
        return self._envs[n]

    def costs(self, params: np.ndarray, seeds: Sequence[int]) -> np.ndarray:
        """``(K, E)`` costs of the ``K`` parameter vectors ``params`` ``(K, N_PARAMS)`` on the
        ``E`` episodes ``seeds``: position RMS (mm) + ``attitude_weight`` x attitude RMS (mrad)
        of the end effector, ``DIVERGED_COST`` where the episode diverged."""
        params = np.atleast_2d(np.asarray(params, dtype=np.float64))
        k, e = params.shape[0], len(seeds)
        n = k * e
        env = self._env(n)
        weights = np.repeat(params.reshape(k, N_ACTIONS, N_FEATURES), e, axis=0)
        obs, _ = env.reset(seed=[int(s) for s in seeds] * k)
        feats = Features(n, env.scene.control_dt)
        sq = np.zeros(n)
        sq_att = np.zeros(n)
        count = np.zeros(n)
        diverged = np.zeros(n, dtype=bool)
        done = np.zeros(n, dtype=bool)
        while not done.all():
            obs, _, terminated, truncated, infos = env.step(actions(weights, feats.update(obs)))
            live = ~done
            err = infos["position_error_m"]
            sq[live] += err[live] ** 2
            sq_att[live] += infos["attitude_error_rad"][live] ** 2
            count[live] += 1
            self.steps += int(live.sum())
            diverged |= live & terminated
            done |= terminated | truncated
        position = 1e3 * np.sqrt(sq / np.maximum(count, 1))
        attitude = 1e3 * np.sqrt(sq_att / np.maximum(count, 1))
        position[diverged] = attitude[diverged] = np.nan
        self.parts = {
            "position_mm": position.reshape(k, e),
            "attitude_mrad": attitude.reshape(k, e),
        }
        cost = position + self.attitude_weight * attitude
        cost[diverged] = DIVERGED_COST
        return cost.reshape(k, e)


def paired_stats(baseline: np.ndarray, policy: np.ndarray) -> Dict[str, float]:
    """Paired statistics of ``policy - baseline`` (one number per held-out seed; lower is
    better): the mean difference and its 95 % CI (t), the paired t-test's and Wilcoxon
    signed-rank test's two-sided p-values, the effect size d_z (mean / sd of the differences)
    and the fraction of seeds where the policy is better."""
    from scipy import stats

    b, p = np.asarray(baseline, float), np.asarray(policy, float)
    d = p - b
    n = len(d)
    sd = float(d.std(ddof=1)) if n > 1 else float("nan")
    half = float(stats.t.ppf(0.975, n - 1) * sd / math.sqrt(n)) if n > 1 else float("nan")
    t = stats.ttest_rel(p, b)
    try:
        w_p = float(stats.wilcoxon(p, b).pvalue)
    except ValueError:  # every difference zero
        w_p = float("nan")
    return {
        "n": n,
        "baseline_mean": float(b.mean()),
        "policy_mean": float(p.mean()),
        "mean_difference": float(d.mean()),
        "ci95": [float(d.mean()) - half, float(d.mean()) + half],
        "relative_change": float(d.mean() / b.mean()),
        "t_test_p": float(t.pvalue),
        "wilcoxon_p": w_p,
        "effect_size_dz": float(d.mean() / sd) if sd > 0 else float("nan"),
        "fraction_better": float((d < 0).mean()),
        "baseline_diverged": int(np.isnan(b).sum() + (b >= DIVERGED_COST).sum()),
        "policy_diverged": int(np.isnan(p).sum() + (p >= DIVERGED_COST).sum()),
    }


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def plot_curve(rows: List[Dict[str, float]], path: Path, title: str, weight: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    g = np.array([r["generation"] for r in rows])
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.fill_between(
        g,
        [r["population_best"] for r in rows],
        [r["population_median"] for r in rows],
        color="tab:blue",
        alpha=0.2,
        label="population: best to median",
    )
    ax.plot(g, [r["mean_policy"] for r in rows], color="tab:blue", label="CMA-ES mean policy")
    ax.plot(g, [r["baseline"] for r in rows], color="black", ls="--", label="baseline (DOb-FLC)")
    ax.set_xlabel("generation")
    ax.set_ylabel(f"cost: position RMS (mm) + {weight:g} x attitude RMS (mrad)\nmean over episodes")
    ax.set_title(title)
    top = max(max(r["baseline"] for r in rows), max(r["mean_policy"] for r in rows))
    ax.set_ylim(0.0, 1.3 * min(top, 50.0))
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    tmp = path.with_name(path.name + ".tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def train(args: argparse.Namespace) -> Dict[str, object]:
    from cmaes import CMA

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    stem = out / args.name
    start = time.perf_counter()
    ev = Evaluator(args.engine, args.duration, attitude_weight=args.attitude_weight)
    opt = CMA(
        mean=np.zeros(N_PARAMS),
        sigma=args.sigma,
        seed=args.seed,
        population_size=args.population,
    )
    zero = np.zeros(N_PARAMS)
    rows: List[Dict[str, float]] = []
    columns = [
        "generation", "episodes", "copy_steps", "wall_s", "sigma",
        "population_best", "population_median", "mean_policy", "baseline",
        "mean_policy_position_mm", "baseline_position_mm", "mean_policy_attitude_mrad",
        "baseline_attitude_mrad",
    ]  # fmt: skip
    curve_path = stem.with_name(stem.name + "-curve.csv")
    with open(curve_path, "w", newline="") as fh:
        w = csv.DictWriter(fh, columns)
        w.writeheader()
        for gen in range(args.generations):
            seeds = [TRAIN_SEED_BASE + gen * args.episodes + j for j in range(args.episodes)]
            xs = np.array([opt.ask() for _ in range(opt.population_size)])
            costs = ev.costs(np.vstack([xs, opt.mean[None, :], zero[None, :]]), seeds).mean(1)
            opt.tell(list(zip(xs, costs[: len(xs)])))
            row = {
                "generation": gen,
                "episodes": (gen + 1) * args.episodes * (len(xs) + 2),
                "copy_steps": ev.steps,
                "wall_s": round(time.perf_counter() - start, 1),
                "sigma": float(opt._sigma),
                "population_best": float(costs[: len(xs)].min()),
                "population_median": float(np.median(costs[: len(xs)])),
                "mean_policy": float(costs[-2]),
                "baseline": float(costs[-1]),
            }
            for part, unit in (("position", "mm"), ("attitude", "mrad")):
                values = ev.parts[f"{part}_{unit}"].mean(1)
                row[f"mean_policy_{part}_{unit}"] = float(values[-2])
                row[f"baseline_{part}_{unit}"] = float(values[-1])
            rows.append(row)
            w.writerow(row)
            fh.flush()
            if not args.quiet:
                print(
                    f"gen {gen:3d}  best {row['population_best']:7.3f}  median "
                    f"{row['population_median']:7.3f}  mean-policy {row['mean_policy']:7.3f}"
                    f"  baseline {row['baseline']:7.3f}  sigma {row['sigma']:.4f}"
                    f"  {row['wall_s']:7.1f} s",
                    flush=True,
                )
    train_wall = time.perf_counter() - start
    policy = np.array(opt.mean)

    held_out = [EVAL_SEED_BASE + i for i in range(args.eval_episodes)]
    results = {}
    per_seed = {}
    for engine in dict.fromkeys([args.engine, *args.transfer_engines]):
        e = ev
        if engine != args.engine:
            e = Evaluator(engine, args.duration, attitude_weight=args.attitude_weight)
        c = e.costs(np.vstack([zero, policy]), held_out)
        results[engine] = {"cost": paired_stats(c[0], c[1])}
        per_seed[engine] = {"baseline_cost": c[0].tolist(), "policy_cost": c[1].tolist()}
        for part, v in e.parts.items():
            results[engine][part] = paired_stats(v[0], v[1])
            per_seed[engine][f"baseline_{part}"] = v[0].tolist()
            per_seed[engine][f"policy_{part}"] = v[1].tolist()
    wall = time.perf_counter() - start

    summary = {
        "task": {
            "scene": SCENE,
            "duration_s": args.duration,
            "randomize": {k: list(v) for k, v in RANDOMIZE.items()},
            "cost": "end effector's position RMS (mm) + "
            f"{args.attitude_weight} x its attitude RMS (mrad) over the episode, ground truth; "
            f"{DIVERGED_COST} if it diverges",
        },
        "policy": {
            "kind": "linear residual on DOb-FLC: clip(W @ features, -1, 1), residual_scale 0.2",
            "features": FEATURES,
            "lowpass_tau_s": LOWPASS_TAU,
            "weights": policy.reshape(N_ACTIONS, N_FEATURES).tolist(),
        },
        "budget": {
            "optimizer": "CMA-ES (cmaes)",
            "seed": args.seed,
            "generations": args.generations,
            "population": args.population,
            "episodes_per_candidate": args.episodes,
            "sigma0": args.sigma,
            "attitude_weight": args.attitude_weight,
            "training_engine": args.engine,
            "training_seeds": [
                TRAIN_SEED_BASE,
                TRAIN_SEED_BASE + args.generations * args.episodes - 1,
            ],
            "copy_steps": ev.steps,
            "threads": 1,
        },
        "curve": {
            "first": rows[0] if rows else None,
            "last": rows[-1] if rows else None,
        },
        "held_out": {
            "seeds": [held_out[0], held_out[-1]] if held_out else [],
            "results": results,
            "per_seed": per_seed,
        },
        "wall_s": {"training": round(train_wall, 1), "total": round(wall, 1)},
    }
    _write_atomic(stem.with_suffix(".json"), json.dumps(summary, indent=1) + "\n")
    if rows:
        title = f"Residual CMA-ES on {SCENE}, windy, randomized"
        plot_curve(rows, stem.with_suffix(".png"), title, args.attitude_weight)
    _write_atomic(stem.with_suffix(".md"), markdown(summary))
    return summary


def markdown(s: Dict[str, object]) -> str:
    b, c, h = s["budget"], s["curve"], s["held_out"]
    lines = [
        "# Residual policy on DOb-FLC: windy hover (python/examples/train_residual.py)",
        "",
        f"CMA-ES, {b['generations']} generations x {b['population']} candidates x "
        f"{b['episodes_per_candidate']} episodes of {s['task']['duration_s']} s on the "
        f"{b['training_engine']} engine, seed {b['seed']}; {b['copy_steps']:,} copy-steps; "
        f"wall time {s['wall_s']['training']} s training, {s['wall_s']['total']} s in all, "
        "one thread.",
        "",
    ]
    if c["first"]:
        f, l = c["first"], c["last"]
        lines += [
            f"Learning curve (cost = position RMS mm + {b['attitude_weight']:g} x attitude RMS "
            "mrad, mean over the generation's episodes):",
            f"generation 0: mean policy {f['mean_policy']:.3f}, baseline "
            f"{f['baseline']:.3f}; generation {l['generation']}: mean policy "
            f"{l['mean_policy']:.3f}, baseline {l['baseline']:.3f}.",
            "",
        ]
    lines += [
        f"Held-out seeds {h['seeds'][0]}..{h['seeds'][-1]}, paired (policy - baseline):",
        "",
        "| engine | measure | n | baseline | policy | difference | 95 % CI | change |"
        " t-test p | Wilcoxon p | d_z | better on | diverged (base/policy) |",
        "|---|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---|",
    ]
    for engine, measure, r in [(e, m, r) for e, rs in h["results"].items() for m, r in rs.items()]:
        lines.append(
            f"| {engine} | {measure} | {r['n']} | {r['baseline_mean']:.3f} | "
            f"{r['policy_mean']:.3f} | "
            f"{r['mean_difference']:+.3f} | [{r['ci95'][0]:+.3f}, {r['ci95'][1]:+.3f}] | "
            f"{100 * r['relative_change']:+.1f} % | {r['t_test_p']:.2g} | {r['wilcoxon_p']:.2g} | "
            f"{r['effect_size_dz']:+.2f} | {100 * r['fraction_better']:.0f} % | "
            f"{r['baseline_diverged']}/{r['policy_diverged']} |"
        )
    return "\n".join(lines) + "\n"


def parse(argv: Optional[Sequence[str]] = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--generations", type=int, default=60)
    p.add_argument("--population", type=int, default=16, help="CMA-ES candidates a generation")
    p.add_argument("--episodes", type=int, default=8, help="training episodes a candidate")
    p.add_argument("--eval-episodes", type=int, default=100, help="held-out seeds")
    p.add_argument("--duration", type=float, default=5.0, help="episode length (s)")
    p.add_argument(
        "--attitude-weight",
        type=float,
        default=ATTITUDE_WEIGHT,
        help="cost per mrad of attitude RMS, per mm of position RMS (0: position alone)",
    )
    p.add_argument("--sigma", type=float, default=0.1, help="CMA-ES initial step size")
    p.add_argument("--seed", type=int, default=0, help="CMA-ES seed")
    p.add_argument("--engine", default="analytic", help="training engine")
    p.add_argument(
        "--transfer-engines", default="rapier", help="held-out test also on these (comma list)"
    )
    p.add_argument("--out", default="docs/learning")
    p.add_argument("--name", default="residual-hover")
    p.add_argument("--quick", action="store_true", help="a tiny budget (< 1 min): a check")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    if a.quick:
        a.generations, a.population, a.episodes, a.eval_episodes, a.duration = 3, 6, 2, 6, 0.5
    for key in ("generations", "population", "episodes", "eval_episodes"):
        if getattr(a, key) < (2 if key in ("population", "eval_episodes") else 1):
            p.error(f"--{key.replace('_', '-')} {getattr(a, key)}: too small")
    if not (math.isfinite(a.attitude_weight) and a.attitude_weight >= 0):
        p.error(f"--attitude-weight {a.attitude_weight}: must be finite and >= 0")
    if not a.duration > 0:
        p.error(f"--duration {a.duration}: must be > 0")
    a.transfer_engines = [e for e in a.transfer_engines.split(",") if e]
    return a


if __name__ == "__main__":
    summary = train(parse())
    print(markdown(summary))
