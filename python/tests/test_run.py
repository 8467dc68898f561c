"""A run from Python is the CLI's run: the same summary and time series, number for number."""

import csv
import json
import math

import numpy as np
import pytest

import uam

# Machine-dependent or naming the outputs: everything else must be identical.
DIFFERENT = {"wall_time_s", "real_time_factor", "files", "robot"}


def cli_run(cli, tmp_path, scene, *args):
    out = tmp_path / "cli"
    cli("run", scene, "--out", str(out), *args)
    summary = json.loads((out / "summary.json").read_text())
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {
        name: np.array([float(r[i]) if r[i] != "" else math.nan for r in body])
        for i, name in enumerate(header)
    }
    return summary, columns


def same(a, b):
    return {k: v for k, v in a.items() if k not in DIFFERENT} == {
        k: v for k, v in b.items() if k not in DIFFERENT
    }


@pytest.mark.parametrize(
    "scene, overrides, args",
    [
        ("scenes/hover.toml", {"duration": 1.0}, ["--duration", "1"]),
        (
            "scenes/paper.toml",
            {"duration": 3.0, "seed": 11, "controller": "dob-pd"},
            ["--duration", "3", "--seed", "11", "--controller", "dob-pd"],
        ),
    ],
)
def test_a_python_run_is_the_cli_run(cli, in_root, tmp_path, scene, overrides, args):
    summary, columns = cli_run(cli, tmp_path, scene, *args)
    result = uam.run(scene, **overrides)
    assert same(result.summary, summary), (result.summary, summary)
    assert list(result.timeseries) == list(columns) == uam.TIMESERIES_COLUMNS
    for name, values in columns.items():
        np.testing.assert_array_equal(result.timeseries[name], values, err_msg=name)
    assert result.complete and result.stop["kind"] == "completed"


def test_the_analytic_engine_override(in_root):
    a = uam.run("scenes/hover.toml", duration=0.5, engine="analytic")
    assert a.summary["engine"] == "analytic"
    # The analytic engine has no contacts: its contact force is absent, not zero.
    assert np.all(np.isnan(a.timeseries["contact_force"]))


def test_a_run_without_its_time_series(in_root):
    r = uam.run("scenes/hover.toml", duration=0.2, timeseries=False)
    assert r.timeseries is None and r.summary["steps"] == 200
    with pytest.raises(ValueError, match="no time series"):
        r.to_pandas()


def test_to_pandas(in_root):
    pd = pytest.importorskip("pandas")
    r = uam.run("scenes/hover.toml", duration=0.2)
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == uam.TIMESERIES_COLUMNS


def test_a_bad_scene_names_the_key(tmp_path, cli, in_root):
    bad = tmp_path / "bad.toml"
    text = (in_root / "scenes" / "hover.toml").read_text()
    bad.write_text(text.replace("duration = 5.0", "duration = -5.0"))
    with pytest.raises(ValueError) as e:
        uam.Scene.load(bad)
    assert "duration" in str(e.value) and ":6:" in str(e.value)
    # The CLI's message, word for word (after its `error: `).
    p = cli("run", str(bad), "--out", str(tmp_path / "o"), check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"error: {e.value}"


def test_a_typo_in_a_key_is_refused(tmp_path, in_root):
    bad = tmp_path / "typo.toml"
    text = (in_root / "scenes" / "hover.toml").read_text()
    bad.write_text(text.replace("seed = 7", "sed = 7"))
    with pytest.raises(ValueError, match="sed"):
        uam.Scene.load(bad)


@pytest.mark.parametrize(
    "overrides, message",
    [
        ({"controller": "dob-lqr"}, "controller `dob-lqr`: expected `dob-flc`, `dob-pd` or `dob-task`"),
        ({"engine": "mujoco"}, "engine `mujoco`: expected `rapier` or `analytic`"),
        ({"duration": -1.0}, "--duration -1: must be a positive number of seconds"),
        ({"gains": "missing-gains.toml"}, "missing-gains.toml"),
    ],
)
def test_bad_overrides_are_value_errors(in_root, overrides, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        uam.Scene.load("scenes/hover.toml", **overrides)


def test_a_python_controller_that_raises_stops_the_run(in_root):
    calls = []

    def broken(m, r):
        calls.append(m.time)
        if len(calls) == 50:
            raise RuntimeError("my controller broke")
        return [2.9, 2.9, 2.9, 2.9, 0.0, 0.0]

    with pytest.raises(RuntimeError, match="my controller broke") as e:
        uam.run("scenes/hover.toml", controller=broken)
    partial = e.value.result
    assert partial.summary["stop"]["kind"] == "error"
    assert partial.summary["steps"] == 49 and len(partial.timeseries["time"]) > 0


def test_a_python_controller_returning_garbage_is_a_value_error(in_root):
    with pytest.raises(ValueError, match="controller's return value: expected 6 values, got 2"):
        uam.run("scenes/hover.toml", controller=lambda m, r: [1.0, 2.0])


def _interrupt_in(seconds):
    import os
    import signal
    import threading

    t = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    t.start()
    return t


def test_ctrl_c_stops_a_long_run_and_keeps_what_it_computed(in_root):
    t = _interrupt_in(0.5)
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            uam.run("scenes/hover.toml", engine="analytic", duration=1e4, timeseries=False)
    finally:
        t.cancel()
    s = e.value.result.summary
    assert s["stop"]["kind"] == "interrupted" and not s["complete"]
    assert 0 < s["steps"] < 1e7


def test_ctrl_c_with_a_python_controller_is_an_interrupt_not_an_error(in_root):
    # The interpreter runs its signal handler inside the controller, so the KeyboardInterrupt
    # comes out of the controller's call: the run is interrupted, not failed.
    import time

    def hold(m, r):
        time.sleep(0.005)  # slow enough that the run is still flying when Ctrl-C comes
        return [2.9, 2.9, 2.9, 2.9, 0.0, 0.0]

    t = _interrupt_in(0.3)
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            uam.run(
                "scenes/hover.toml",
                controller=hold,
                engine="analytic",
                duration=1e4,
                timeseries=False,
            )
    finally:
        t.cancel()
    s = e.value.result.summary
    assert s["stop"]["kind"] == "interrupted" and not s["complete"], s["stop"]
    assert "KeyboardInterrupt" in s["stop"]["reason"]
    assert 0 < s["steps"] < 1e7


@pytest.mark.parametrize(
    "overrides, name",
    [
        ({"seed": 2**64}, "seed"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
        ({"seed": "7"}, "seed"),
        ({"seed": True}, "seed"),
        ({"duration": "1"}, "duration"),
        ({"duration": 10**400}, "duration"),
        ({"duration": [1.0]}, "duration"),
    ],
)
def test_bad_numbers_are_value_errors_naming_the_parameter(in_root, overrides, name):
    with pytest.raises(ValueError, match=f"^{name}: expected"):
        uam.Scene.load("scenes/hover.toml", **overrides)
    with pytest.raises(ValueError, match=f"^{name}: expected"):
        uam.run("scenes/hover.toml", **overrides)


def test_bad_numbers_elsewhere_are_value_errors_naming_the_parameter(in_root, tmp_path):
    sim = uam.Sim(uam.Scene.load("scenes/hover.toml", duration=0.1))
    for seed in [2**64, -3, "x", 0.5]:
        with pytest.raises(ValueError, match="^seed: expected"):
            sim.reset(seed=seed)
    # The largest seed is accepted.
    sim.reset(seed=2**64 - 1)
    robot = uam.Robot.load()
    q = [0.0] * 8
    with pytest.raises(ValueError, match="^payload_mass: expected a number"):
        robot.dynamics(q, q, payload_mass="heavy")
    for jobs in [2**64, -1, "2"]:
        with pytest.raises(ValueError, match="^jobs: expected"):
            uam.sweep("scenes/hover.toml", seeds=1, out=str(tmp_path / "s"), jobs=jobs, duration=0.1)


def test_compare_keys_a_users_controller_by_its_name(in_root):
    # A user's controller (all commands zero: the robot falls) under its own name beside the
    # built-in DOb-PD: each column holds its own run's summary.
    def mine(m, r):
        return [0.0] * 6

    res = uam.compare("scenes/hover.toml", {"dob-pd": "dob-pd", "mine": mine}, duration=0.3)
    assert list(res.runs) == ["dob-pd", "mine"]
    assert res.runs["mine"].summary["controller"] == "mine"
    rms = next(r for r in res.table["rows"] if r["metric"] == "rms_z")
    # The table is built in Rust from the summaries' JSON text; serde_json's default float
    # parser may land one ulp from Python's (it is not correctly rounded), hence rel=1e-15.
    assert rms["mine"] == pytest.approx(res.runs["mine"].summary["rms_error"]["z"], rel=1e-15)
    assert rms["dob-pd"] == pytest.approx(res.runs["dob-pd"].summary["rms_error"]["z"], rel=1e-15)
    assert rms["mine"] > rms["dob-pd"], "a falling robot tracks z worse than a flying one"
    assert "mine_better" in res.table and "pd_better" in res.table
    assert "| metric | unit | dob-pd | mine | better |" in res.markdown
