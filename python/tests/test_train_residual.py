"""python/examples/train_residual.py's pieces (features, policy, rollouts, statistics) and its
quick mode. The pieces need numpy and gymnasium only; the quick mode and the statistics run
only where ``cmaes``, ``scipy`` and ``matplotlib`` are installed (CI does not install them)."""

import importlib.util
import json

import numpy as np
import pytest

pytest.importorskip("gymnasium")

from uam.gym import AerialGraspEnv  # noqa: E402


@pytest.fixture(scope="module")
def tr(root):
    spec = importlib.util.spec_from_file_location(
        "train_residual", root / "python" / "examples" / "train_residual.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(autouse=True)
def _in_root(root, monkeypatch):
    monkeypatch.chdir(root)  # the script's scene path is relative to the repository root


def _obs(tr, error_x=0.0):
    """An observation (2 copies) whose measurement equals its reference, but for `error_x`
    (m) on the base's x."""
    o = np.zeros((2, len(tr._NAMES)), dtype=np.float32)
    o[:, tr._REF_POS] = [0.1, -0.2, 1.0]
    o[:, tr._MEAS_POS] = [0.1, -0.2, 1.0]
    o[:, tr._REF_ATT] = o[:, tr._MEAS_ATT] = [-1.5, 0.02, -0.01]
    o[:, tr._REF_JOINT] = o[:, tr._MEAS_JOINT] = [1.27, 0.0]
    o[:, tr._MEAS_POS[0]] += error_x
    return o


def test_features_of_a_tracked_reference_are_the_bias_alone(tr):
    f = tr.Features(2, 1e-3).update(_obs(tr))
    assert f.shape == (2, tr.N_FEATURES)
    np.testing.assert_allclose(f[:, 0], 1.0)
    np.testing.assert_allclose(f[:, 1:], 0.0, atol=1e-6)


def test_integral_feature_integrates_a_constant_error(tr):
    feats, dt, e = tr.Features(2, 1e-3), 1e-3, 2e-3  # 2 mm on x for 100 periods
    for _ in range(100):
        f = feats.update(_obs(tr, e))
    # The low-passed error starts at the first sample, so it is the error itself.
    np.testing.assert_allclose(f[:, tr.FEATURES.index("e_x")], e / 0.01, rtol=1e-5)
    np.testing.assert_allclose(f[:, tr.FEATURES.index("int_e_x")], 100 * dt * e / 0.01, rtol=1e-5)
    np.testing.assert_allclose(f[:, tr.FEATURES.index("int_e_y")], 0.0, atol=1e-6)


def test_actions_are_linear_and_clipped(tr):
    f = np.ones((2, tr.N_FEATURES))
    w = np.zeros((2, 6, tr.N_FEATURES))
    np.testing.assert_array_equal(tr.actions(w, f), 0.0)
    w[0, 2, 0] = 0.3
    w[1, 5, :] = 1.0  # 12 > 1: clipped
    a = tr.actions(w, f)
    assert a[0, 2] == pytest.approx(0.3) and a[1, 5] == 1.0
    assert np.count_nonzero(a) == 2


def test_zero_policy_costs_are_the_baseline_controllers(tr):
    # Independent path: the single environment, stepped with zero residuals.
    duration, seeds = 0.3, [5, 1_000_003]
    ev = tr.Evaluator("analytic", duration)
    costs = ev.costs(np.zeros((2, tr.N_PARAMS)), seeds)
    env = AerialGraspEnv(
        tr.SCENE, "residual", randomize=tr.RANDOMIZE, engine="analytic", duration=duration
    )
    for j, s in enumerate(seeds):
        env.reset(seed=s)
        errors, attitude = [], []
        while True:
            _, _, terminated, truncated, info = env.step(np.zeros(6, dtype=np.float32))
            errors.append(info["position_error_m"])
            attitude.append(info["attitude_error_rad"])
            if terminated or truncated:
                break
        rms_mm = 1e3 * np.sqrt(np.mean(np.square(errors)))
        rms_mrad = 1e3 * np.sqrt(np.mean(np.square(attitude)))
        assert ev.parts["position_mm"][0, j] == pytest.approx(rms_mm, rel=1e-12)
        assert ev.parts["attitude_mrad"][0, j] == pytest.approx(rms_mrad, rel=1e-12)
        assert costs[0, j] == pytest.approx(rms_mm + 0.1 * rms_mrad, rel=1e-12)
        assert costs[1, j] == costs[0, j]
    assert costs[0, 0] != costs[0, 1]  # two seeds, two episodes
    # A large residual changes the episode (the weights reach the plant).
    push = np.zeros(tr.N_PARAMS)
    push[0] = 0.5  # bias -> F1
    assert ev.costs(push[None, :], seeds[:1])[0, 0] != costs[0, 0]


def test_paired_stats(tr):
    pytest.importorskip("scipy")
    rng = np.random.default_rng(0)
    base = rng.uniform(4.0, 6.0, 40)
    pol = base - 0.5 + rng.normal(0.0, 0.1, 40)
    r = tr.paired_stats(base, pol)
    d = pol - base
    assert r["n"] == 40
    assert r["mean_difference"] == pytest.approx(d.mean())
    assert r["ci95"][0] < d.mean() < r["ci95"][1] < 0.0
    assert r["effect_size_dz"] == pytest.approx(d.mean() / d.std(ddof=1))
    assert r["fraction_better"] == 1.0
    assert r["t_test_p"] < 1e-10 and r["wilcoxon_p"] < 1e-6
    same = tr.paired_stats(base, base + rng.normal(0.0, 0.1, 40))
    assert same["t_test_p"] > 0.01


def test_quick_mode_writes_its_results_and_repeats(tr, tmp_path):
    for name in ("cmaes", "scipy", "matplotlib"):
        pytest.importorskip(name)
    argv = ["--quick", "--quiet", "--transfer-engines", "", "--out"]
    a = tr.train(tr.parse(argv + [str(tmp_path / "a")]))
    b = tr.train(tr.parse(argv + [str(tmp_path / "b")]))
    assert a["policy"]["weights"] == b["policy"]["weights"]  # deterministic from the seed
    assert np.any(np.array(a["policy"]["weights"]) != 0.0)
    for suffix in (".json", ".md", ".png", "-curve.csv"):
        assert (tmp_path / "a" / f"residual-hover{suffix}").stat().st_size > 0
    saved = json.loads((tmp_path / "a" / "residual-hover.json").read_text())
    rows = (tmp_path / "a" / "residual-hover-curve.csv").read_text().splitlines()
    assert len(rows) == 1 + saved["budget"]["generations"]
    held = saved["held_out"]
    assert list(held["results"]) == ["analytic"]
    # The held-out baseline is the zero policy on the held-out seeds, disjoint from training.
    seeds = list(range(held["seeds"][0], held["seeds"][1] + 1))
    assert min(seeds) > saved["budget"]["training_seeds"][1]
    ev = tr.Evaluator("analytic", saved["task"]["duration_s"])
    np.testing.assert_allclose(
        held["per_seed"]["analytic"]["baseline_cost"], ev.costs(np.zeros(tr.N_PARAMS), seeds)[0]
    )
    assert set(held["results"]["analytic"]) == {"cost", "position_mm", "attitude_mrad"}
