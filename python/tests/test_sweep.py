"""`uam.sweep` is `uam sweep`: the same rows, in parallel, resumable."""

import csv

import numpy as np
import pytest

import uam

TIMING = {"real_time_factor"}


def test_a_python_sweep_is_the_cli_sweep(cli, in_root, tmp_path):
    args = ["--seeds", "0..3", "--controller", "both",
            "--engine", "analytic", "--duration", "1", "--jobs", "2"]
    cli("sweep", "scenes/hover.toml", "--out", str(tmp_path / "cli"), *args)
    with open(tmp_path / "cli" / "runs.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    res = uam.sweep("scenes/hover.toml", seeds=range(0, 3), controller=["dob-flc", "dob-pd"],
                    engine="analytic", duration=1.0, jobs=2)
    assert len(res) == len(rows) == 6 and res.out is None
    by_id = {r["run_id"]: r for r in rows}
    for i, run_id in enumerate(res.columns["run_id"]):
        row = by_id[run_id]
        for name, values in res.columns.items():
            if name in TIMING or name == "run_id":
                continue
            v = values[i]
            if isinstance(v, str):
                assert v == row[name], name
            elif row[name] == "":
                assert np.isnan(v), name
            elif row[name] in ("true", "false"):
                assert v == (1.0 if row[name] == "true" else 0.0), name
            else:
                assert float(row[name]) == float(v), name


def test_a_kept_sweep_folder_resumes(in_root, tmp_path):
    out = tmp_path / "kept"
    a = uam.sweep("scenes/hover.toml", seeds=2, controller="dob-pd", engine="analytic",
                  duration=0.2, out=out, jobs=1)
    assert (out / "runs.csv").is_file() and a.out == str(out)
    b = uam.sweep("scenes/hover.toml", seeds=2, controller="dob-pd", engine="analytic",
                  duration=0.2, out=out, jobs=1)
    assert b.columns["run_id"] == a.columns["run_id"]
    with pytest.raises(ValueError, match="sweep"):
        uam.sweep("scenes/hover.toml", seeds=3, controller="dob-pd", engine="analytic",
                  duration=0.2, out=out)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"seeds": "5..2"}, "seeds"),
        ({"seeds": range(0, 10, 2)}, "step 1"),
        ({"seeds": 2, "controller": "dob-x"}, "controller `dob-x`"),
        ({"seeds": 2, "vary": ["noise.std"]}, "KEY=A:B:N"),
        ({"seeds": 2, "vary": ["noise.std=-1,0.1"]}, "noise.std"),
    ],
)
def test_bad_sweeps_are_value_errors(in_root, kwargs, message):
    with pytest.raises(ValueError, match=message):
        uam.sweep("scenes/hover.toml", duration=0.1, engine="analytic", **kwargs)


def test_a_loaded_scene_is_refused_rather_than_its_overrides_dropped(in_root):
    scene = uam.Scene.load("scenes/hover.toml", duration=0.1)
    with pytest.raises(ValueError, match="pass the scene file's path"):
        uam.sweep(scene, seeds=1)


def test_ctrl_c_stops_a_sweep_and_keeps_its_finished_rows(in_root, tmp_path):
    import os
    import signal
    import threading

    t = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    t.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            uam.sweep("scenes/hover.toml", seeds=400, controller="dob-pd", engine="analytic",
                      duration=2.0, out=tmp_path / "s", jobs=2)
    finally:
        t.cancel()
    done = len(e.value.result)
    assert 0 < done < 400
    # The same call resumes where it stopped.
    with open(tmp_path / "s" / "runs.csv") as f:
        assert sum(1 for _ in f) - 1 == done


def test_a_sweep_releases_the_interpreter(in_root):
    import threading
    import time

    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.perf_counter()
    try:
        uam.sweep("scenes/hover.toml", seeds=40, controller="dob-pd", engine="analytic",
                  duration=1.0, jobs=1)
    finally:
        done.set()
        t.join()
    elapsed = time.perf_counter() - start
    during = [x for x in ticks if start <= x <= start + elapsed]
    # A thread holding the interpreter would starve the counter; released, it ticks about
    # every millisecond throughout.
    assert elapsed > 0.05 and len(during) > 0.3 * elapsed / 0.001
