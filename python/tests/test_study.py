"""`uam.study` is `uam study` and `uam.tune` is `uam tune`: the same library drivers, so the same
`study.json` / `tune.json` for the same inputs; `uam.compare` is `uam compare`'s table."""

import json

import pytest

import uam

STUDY = {"seeds": "0..3", "engine": "analytic", "duration": "0.5", "resamples": "200"}


def test_a_python_study_is_the_cli_study(cli, in_root, tmp_path):
    cli("study", "scenes/hover.toml", "--out", str(tmp_path / "cli"), "--jobs", "2",
        *[a for k, v in STUDY.items() for a in (f"--{k}", v)])
    expected = json.loads((tmp_path / "cli" / "study.json").read_text())
    got = uam.study("scenes/hover.toml", seeds=range(0, 3), engine="analytic", duration=0.5,
                    resamples=200, jobs=2, out=tmp_path / "py")
    assert got == expected
    # The file it wrote is the report it returned, and the statistics are there.
    assert json.loads((tmp_path / "py" / "study.json").read_text()) == got
    assert got["study"]["seeds"] == 3 and got["study"]["metrics"]
    assert (tmp_path / "py" / "report.md").is_file()


def test_a_study_over_conditions_names_them(in_root):
    got = uam.study("scenes/hover.toml", seeds=2, engine="analytic", duration=0.3,
                    resamples=50, vary=["wind.mean_speed=1,2"])
    assert "study" not in got
    assert got["conditions"]["keys"] == ["wind.mean_speed"]
    assert [c["values"] for c in got["conditions"]["conditions"]] == [[1.0], [2.0]]
    assert got["vary"][0]["key"] == "wind.mean_speed"


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"seeds": 1}, "at least 2 seeds"),
        ({"seeds": 2, "alpha": 1.5}, "alpha"),
        ({"seeds": 2, "controllers": ["dob-pd"]}, "at least two controllers"),
        ({"seeds": 2, "gains": {"dob-x": "g.toml"}}, "controller `dob-x`"),
    ],
)
def test_bad_study_input_is_a_value_error(in_root, kwargs, message):
    with pytest.raises(ValueError, match=message):
        uam.study("scenes/hover.toml", engine="analytic", duration=0.2, **kwargs)


TUNE = ["--controller", "dob-pd", "--engine", "analytic", "--duration", "0.3",
        "--budget", "4", "--particles", "2", "--seeds", "1000..1001",
        "--holdout", "2000..2001", "--no-rapier", "--jobs", "2"]
# What differs between two tunings of the same inputs: the call and the wall time.
UNSHARED = {"command", "search_wall_s"}


def test_a_python_tuning_is_the_cli_tuning(cli, in_root, tmp_path):
    cli("tune", "scenes/hover.toml", "--out", str(tmp_path / "cli"), *TUNE)
    expected = json.loads((tmp_path / "cli" / "tune.json").read_text())
    got = uam.tune("scenes/hover.toml", controller="dob-pd", engine="analytic", duration=0.3,
                   budget=4, particles=2, seeds="1000..1001", holdout="2000..2001",
                   rapier=False, jobs=2, out=tmp_path / "py")
    assert got["complete"] and got["evaluations"] == 4
    assert {k: v for k, v in got.items() if k not in UNSHARED} == {
        k: v for k, v in expected.items() if k not in UNSHARED}
    assert got["command"] == ["uam.tune (Python)"]
    assert (tmp_path / "py" / "gains.toml").read_text().split("\n", 2)[2] == (
        tmp_path / "cli" / "gains.toml").read_text().split("\n", 2)[2]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"tol": 1.5}, "tol 1.5"),
        ({"agree": 0.0}, "agree 0"),
        ({"restarts": 0}, "--restarts 0"),
        ({"controller": "dob-x"}, "controller `dob-x`"),
    ],
)
def test_bad_tune_input_is_a_value_error(in_root, kwargs, message):
    args = {"controller": "dob-pd", "duration": 0.2, "budget": 4, "particles": 2,
            "rapier": False, **kwargs}
    with pytest.raises(ValueError, match=message):
        uam.tune("scenes/hover.toml", **args)


def test_a_python_comparison_is_the_cli_comparison(cli, in_root, tmp_path):
    cli("compare", "scenes/hover.toml", "--out", str(tmp_path / "cli"), "--duration", "0.5")
    expected = json.loads((tmp_path / "cli" / "comparison.json").read_text())
    got = uam.compare("scenes/hover.toml", duration=0.5)
    def rows(table):
        return [r for r in table["rows"] if not r["timing"]]

    # The Python table is made from the summaries' JSON text, whose floats serde_json reads
    # back to within an ulp: equal to 1e-12, not bit for bit.
    assert len(rows(got.table)) == len(rows(expected["table"])) > 10
    for g, e in zip(rows(got.table), rows(expected["table"])):
        assert g.keys() == e.keys() and g["metric"] == e["metric"]
        for k, v in e.items():
            if isinstance(v, float):
                assert g[k] == pytest.approx(v, rel=1e-12, abs=0), (e["metric"], k)
            else:
                assert g[k] == v, (e["metric"], k)
