"""Every argument goes through one checked conversion (``python/src/convert.rs``): an integer
parameter refuses floats, bools, strings, negatives and values past its limit, a real one
refuses strings and bools, a sequence of names refuses a bare string, a path refuses a number;
each with a ``ValueError`` that names the parameter (never pyo3's ``TypeError`` or
``OverflowError``, nor an ``AttributeError``). Sizes are checked before anything is allocated
(the copies of a batch against their estimated memory), an object that belongs to its thread
refuses another with a ``RuntimeError`` (not a Rust panic), and a closed environment refuses
to step."""

import os
import resource
import subprocess
import sys
import threading

import numpy as np
import pytest

import uam
from uam._uam import GraspBatch

HOVER = "scenes/hover.toml"
SHORT = dict(engine="analytic", duration=0.05)
U64_MAX = 2**64 - 1


# -- The examples of the issue ------------------------------------------------------------


def test_study_seeds_of_the_wrong_type_name_the_parameter(in_root):
    with pytest.raises(ValueError, match=r"^seeds: expected a count.*got 2\.5 \(float\)"):
        uam.study(HOVER, seeds=2.5)
    with pytest.raises(ValueError, match=r"^seeds\[1\]: expected an integer .* got 1\.5"):
        uam.study(HOVER, seeds=[1, 1.5])
    with pytest.raises(ValueError, match=r"^seeds: .*got True \(bool\)"):
        uam.study(HOVER, seeds=True)
    with pytest.raises(ValueError, match=r"^holdout: expected a count.*got None"):
        uam.tune(HOVER, controller="dob-pd", holdout=None)


def test_a_bare_string_is_not_a_list_of_names(in_root):
    # Iterated, 'dob-flc' would be the controllers 'd', 'o', 'b', ...
    with pytest.raises(ValueError, match=r"^controllers: expected a list of strings, got the string 'dob-flc'"):
        uam.study(HOVER, seeds=2, controllers="dob-flc")
    with pytest.raises(ValueError, match=r"^vary: expected a list of strings, got the string"):
        uam.study(HOVER, seeds=2, vary="wind.mean_speed=1,2")
    with pytest.raises(ValueError, match=r"^controllers: expected a list of strings, got the string 'dob-pd'"):
        uam.compare(HOVER, "dob-pd", duration=0.1)
    with pytest.raises(ValueError, match=r"^controllers\[1\]: expected a string, got 3 \(int\)"):
        uam.study(HOVER, seeds=2, controllers=["dob-flc", 3])
    with pytest.raises(ValueError, match=r"^controller: expected a list of strings, got 5 \(int\)"):
        uam.sweep(HOVER, seeds=2, controller=5)
    # A single name is still one controller where the parameter says so (sweep's `controller`).
    with pytest.raises(ValueError, match=r"^vary: expected a list of strings"):
        uam.sweep(HOVER, seeds=2, controller="dob-pd", vary="noise.std=0.001,0.002")


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"budget": -1}, r"^budget: expected an integer from 0 to \d+, got -1 \(int\) \(out of range\)"),
        ({"budget": 2**64}, r"^budget: expected an integer .* \(out of range\)"),
        ({"budget": 40.0}, r"^budget: expected an integer .*got 40\.0 \(float\)"),
        ({"particles": True}, r"^particles: expected an integer .*got True \(bool\)"),
        ({"patience": "5"}, r"^patience: expected an integer .*got '5' \(str\)"),
        ({"seed": -3}, r"^seed: expected an integer from 0 to 18446744073709551615"),
        ({"tol": "small"}, r"^tol: expected a number, got 'small' \(str\)"),
        ({"rapier": "no"}, r"^rapier: expected True or False, got 'no' \(str\)"),
        ({"rapier": 0}, r"^rapier: expected True or False, got 0 \(int\)"),
        ({"engine": 1}, r"^engine: expected a string, got 1 \(int\)"),
        ({"controller": ["dob-pd"]}, r"^controller: expected a string, got \['dob-pd'\] \(list\)"),
        ({"robot": 7}, r"^robot: expected a path \(str or os.PathLike\), got 7 \(int\)"),
    ],
)
def test_tune_arguments_of_the_wrong_type_name_the_parameter(in_root, kwargs, message):
    args = {"controller": "dob-pd", "duration": 0.2, "budget": 4, "particles": 2,
            "rapier": False, **kwargs}
    with pytest.raises(ValueError, match=message):
        uam.tune(HOVER, **args)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"resamples": -5}, r"^resamples: expected an integer from 0 to"),
        ({"resamples": 1e3}, r"^resamples: expected an integer .*\(float\)"),
        ({"bootstrap_seed": 2**64}, r"^bootstrap_seed: .*\(out of range\)"),
        ({"alpha": "0.05"}, r"^alpha: expected a number, got '0.05' \(str\)"),
        ({"margin": True}, r"^margin: expected a number, got True \(bool\)"),
        ({"jobs": -1}, r"^jobs: expected an integer"),
        ({"baseline": 2}, r"^baseline: expected a string, got 2 \(int\)"),
        ({"gains": ["dob-pd", "g.toml"]}, r"^gains: expected a dict from a controller's name"),
        ({"gains": {"dob-pd": 3}}, r"^gains\[\"dob-pd\"\]: expected a path"),
        ({"out": 3}, r"^out: expected a path"),
    ],
)
def test_study_arguments_of_the_wrong_type_name_the_parameter(in_root, kwargs, message):
    with pytest.raises(ValueError, match=message):
        uam.study(HOVER, seeds=2, engine="analytic", duration=0.2, **kwargs)


def test_scene_and_run_arguments_name_the_parameter(in_root):
    with pytest.raises(ValueError, match=r"^scene: expected a Scene or a scene file's path, got 3"):
        uam.run(3)
    with pytest.raises(ValueError, match=r"^path: expected a path"):
        uam.Scene.load(3.5)
    with pytest.raises(ValueError, match=r"^controller: expected a string, got 1 \(int\)"):
        uam.Scene.load(HOVER, controller=1)
    with pytest.raises(ValueError, match=r"^gains: expected a path"):
        uam.Scene.load(HOVER, gains=1.0)
    with pytest.raises(ValueError, match=r"^path: expected a path"):
        uam.Robot.load(5)
    scene = uam.Scene.load(HOVER, duration=0.01, engine="analytic")
    with pytest.raises(ValueError, match=r"^timeseries: expected True or False, got 'yes'"):
        uam.run(scene, timeseries="yes")
    with pytest.raises(ValueError, match=r"^controller: expected a callable controller\(measurement, reference\), got 5 \(int\)"):
        uam.run(scene, controller=5)
    with pytest.raises(ValueError, match=r"^scene: expected a uam.Scene \(uam.Scene.load\(path\)\), got 'scenes/hover.toml' \(str\)"):
        uam.Sim(HOVER)
    with pytest.raises(ValueError, match=r"^scene: expected a uam.Scene"):
        GraspBatch(HOVER, 1, "residual", 0.2, 1.0, 1.0, 0.1, 0.5)


def test_a_seed_that_is_not_an_integer_is_refused_by_every_reset(in_root):
    gym = pytest.importorskip("gymnasium")
    from uam.gym import AerialGraspEnv
    from uam.vector import VecEnv

    sim = uam.Sim(uam.Scene.load(HOVER, **SHORT))
    env = AerialGraspEnv(HOVER, **SHORT)
    vec = VecEnv(HOVER, 2, threads=1, **SHORT)
    for bad, why in [(1.5, r"1\.5 \(float\)"), (True, r"True \(bool\)"), (-1, r"-1 \(int\) \(out of range\)"),
                     ("3", r"'3' \(str\)"), (2**64, r"18446744073709551616 \(int\) \(out of range\)")]:
        for reset in (sim.reset, env.reset, vec.reset):
            with pytest.raises(ValueError, match=rf"^seed: expected an integer from 0 to \d+, got {why}"):
                reset(seed=bad)
        with pytest.raises(ValueError, match=rf"^seed: expected an integer .*got {why}"):
            vec.reset(seed=[0, bad])
    # A vector environment's copies take seed + i: the last seed leaves room for them.
    with pytest.raises(ValueError, match=rf"^seed: expected an integer from 0 to {U64_MAX - 1}"):
        vec.reset(seed=U64_MAX)
    # numpy's integers are integers.
    assert sim.reset(seed=np.uint64(4)).time == 0.0 and sim.seed == 4
    with_numpy, _ = vec.reset(seed=np.int64(7))
    with_int, _ = vec.reset(seed=7)
    assert np.array_equal(with_numpy, with_int)
    vec.close()


def test_vec_env_arguments_name_the_parameter(in_root):
    pytest.importorskip("gymnasium")
    from uam.vector import VecEnv

    for bad, message in [
        (2**64, r"^num_envs: expected an integer from 1 to \d+, got 18446744073709551616 \(int\) \(out of range\)"),
        (2.0, r"^num_envs: expected an integer .*got 2\.0 \(float\)"),
        (True, r"^num_envs: expected an integer .*got True \(bool\)"),
        (0, r"^num_envs: expected an integer from 1 to"),
        ("4", r"^num_envs: expected an integer .*got '4' \(str\)"),
    ]:
        with pytest.raises(ValueError, match=message):
            VecEnv(HOVER, bad, **SHORT)
    with pytest.raises(ValueError, match=r"^threads: expected an integer from 1 to"):
        VecEnv(HOVER, 2, threads=0, **SHORT)
    with pytest.raises(ValueError, match=r"^threads: expected an integer .*\(float\)"):
        VecEnv(HOVER, 2, threads=1.5, **SHORT)
    with pytest.raises(ValueError, match=r"^residual_scale: expected a number, got 'big' \(str\)"):
        VecEnv(HOVER, 2, residual_scale="big", **SHORT)
    with pytest.raises(ValueError, match=r"^hold_bonus: expected a number, got None"):
        VecEnv(HOVER, 2, hold_bonus=None, **SHORT)


# -- Sizes before allocation ---------------------------------------------------------------


def test_a_huge_batch_is_refused_from_its_count_before_any_copy_is_made(in_root):
    pytest.importorskip("gymnasium")
    import gymnasium
    from uam.vector import VecEnv

    scene = uam.Scene.load(HOVER, engine="rapier")
    per_copy = GraspBatch.copy_bytes(scene)
    most = (16 << 30) // per_copy
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    for n in (10**6, most + 1, U64_MAX):
        with pytest.raises(ValueError, match=rf"^num_envs: the copies' memory would be .* \({n} copies of about {per_copy} bytes\), more than the limit of 16 GiB \({most} copies\)"):
            VecEnv(scene, n)
    with pytest.raises(ValueError, match=r"^num_envs: the copies' memory would be"):
        gymnasium.make_vec("uam/AerialGrasp-v0", num_envs=10**6, vectorization_mode="vector_entry_point")
    # Refused from the counts: the peak memory did not grow by even one copy per thousand asked.
    grown = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) * 1024
    assert grown < 1000 * per_copy


# Resident memory per copy of a batch made, reset and stepped 300 periods (past the onboard
# estimator's 0.25 s history, which grows to its bound and stays there), in a fresh
# interpreter: in this one, memory freed by earlier tests would be reused and hide the cost.
MEASURE = """
import os, sys
import numpy as np
import uam
from uam._uam import GraspBatch

def rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")

s = uam.Scene.load(sys.argv[1], engine=sys.argv[2])
n = 200
GraspBatch(s, 1, "residual", 0.2, 1.0, 1.0, 0.1, 0.5, threads=1)  # the first-use costs
before = rss()
batch = GraspBatch(s, n, "residual", 0.2, 1.0, 1.0, 0.1, 0.5, threads=1)
batch.reset(np.arange(n, dtype=np.uint64))
a, reset, seeds = np.zeros((n, 6)), np.zeros(n, dtype=np.bool_), np.zeros(n, dtype=np.uint64)
for _ in range(300):
    batch.step(a, reset, seeds)
print((rss() - before) / n, GraspBatch.copy_bytes(s))
"""


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="needs Linux's /proc")
@pytest.mark.parametrize("scene, engine", [(HOVER, "rapier"), (HOVER, "analytic"),
                                           ("scenes/paper.toml", "rapier"),
                                           ("scenes/onboard.toml", "analytic")])
def test_the_estimate_of_a_copy_is_not_below_what_a_copy_takes(in_root, scene, engine):
    out = subprocess.run([sys.executable, "-c", MEASURE, scene, engine], cwd=in_root,
                         capture_output=True, text=True, check=True).stdout.split()
    taken, estimate = float(out[0]), int(out[1])
    assert taken <= estimate, (taken, estimate)
    # And not so far above that it refuses batches that would fit.
    assert estimate < 8 * max(taken, 16 << 10), (taken, estimate)


# -- Threads ----------------------------------------------------------------------------------


def _in_thread(f):
    """Calls ``f`` on a new thread; what it raised (or ``None``)."""
    out = []

    def run():
        try:
            f()
            out.append(None)
        except BaseException as e:  # noqa: BLE001 - the test inspects it
            out.append(e)

    t = threading.Thread(target=run)
    t.start()
    t.join()
    return out[0]


def test_a_sim_used_from_another_thread_is_a_runtime_error_not_a_panic(in_root, capfd):
    sim = uam.Sim(uam.Scene.load(HOVER, **SHORT))
    for call in (lambda: sim.step_controller(), lambda: sim.reset(seed=1), lambda: sim.time,
                 lambda: sim.truth()):
        e = _in_thread(call)
        assert isinstance(e, RuntimeError) and type(e) is RuntimeError, repr(e)
        assert str(e).startswith("a uam.Sim belongs to the thread that made it"), str(e)
    assert "panicked" not in capfd.readouterr().err
    # Its own thread still steps it, and a Sim made in a thread is that thread's.
    assert sim.step_controller().step == 1
    made = []
    assert _in_thread(lambda: made.append(uam.Sim(uam.Scene.load(HOVER, **SHORT)).step_controller().step)) is None
    assert made == [1]


def test_a_vec_env_used_from_another_thread_is_a_runtime_error(in_root, capfd):
    pytest.importorskip("gymnasium")
    from uam.vector import VecEnv

    vec = VecEnv(HOVER, 2, threads=2, **SHORT)
    vec.reset(seed=0)
    e = _in_thread(lambda: vec.step(np.zeros((2, 6))))
    assert type(e) is RuntimeError and "belongs to the thread that made it" in str(e), repr(e)
    assert "panicked" not in capfd.readouterr().err
    obs, *_ = vec.step(np.zeros((2, 6)))
    assert obs.shape == (2, 37)
    vec.close()


# -- Use after close ---------------------------------------------------------------------------


def test_a_closed_vec_env_refuses_to_step(in_root):
    pytest.importorskip("gymnasium")
    from uam.vector import VecEnv

    vec = VecEnv(HOVER, 2, threads=1, **SHORT)
    vec.reset(seed=0)
    vec.close()
    for call in (lambda: vec.step(np.zeros((2, 6))), lambda: vec.reset(seed=0),
                 lambda: vec.stop_reason(0)):
        with pytest.raises(RuntimeError, match=r"^VecEnv: closed \(close\(\) was called\); make a new one"):
            call()
