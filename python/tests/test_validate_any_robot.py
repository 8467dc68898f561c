"""`uam validate-dynamics --robot URDF --data TOML` on the aerial robots of PyPI's
example-robot-data (issue 29, item 5): the generic multibody model against the engine's world
of any robot (the mass matrix through the velocity map to 1e-9, the free accelerations under
random rotor thrusts and joint torques to 1e-6) for IRI's Borinot (`borinot_flying_arm_2`, six
coplanar rotors, a 2-joint arm), PX4's iris (`iris`, rotors by link, every propeller joint
frozen: no joint left) and the tilted-rotor hexarotor with a 5-joint arm
(`hextilt_flying_arm_5`, rotors as eagle-mpc gives them), their meshes found through
`--package-path` (the engine's validation world has no colliders, so mesh collision geometry
does not stop it).

Needs `example-robot-data` (PyPI; the `test` extra, installed by `cargo xtask ci`): skipped,
saying so, where it is not installed.
"""

import json
from pathlib import Path

import pytest

robots_loader = pytest.importorskip(
    "example_robot_data.robots_loader",
    reason="needs `example-robot-data` (pip install example-robot-data)",
)

DATA = Path(__file__).resolve().parent / "data"
SAMPLES = 50


def erd_urdf(key) -> Path:
    """The URDF of example-robot-data's robot `key` (as test_model_pinocchio.py finds it)."""
    loader = robots_loader.ROBOTS[key]
    path = Path(loader.path) / loader.urdf_subpath / loader.urdf_filename
    return Path(robots_loader.getModelPath(str(path))) / path


def erd_packages():
    """`--package-path` to the folder holding the package `example-robot-data`, whose meshes
    the URDFs name by `package://example-robot-data/...`."""
    return ["--package-path", str(erd_urdf("borinot").resolve().parents[4])]


# (robot key, robot data file, coordinates, engine DoFs)
ROBOTS = [
    ("borinot", "borinot_flying_arm_2.toml", 8, 8),
    ("iris", "iris.toml", 6, 6),
    ("hextilt", "hextilt_flying_arm_5.toml", 11, 11),
]


@pytest.mark.parametrize("key,data,nv,dofs", ROBOTS, ids=[r[0] for r in ROBOTS])
def test_the_engine_agrees_with_the_generic_model(cli, key, data, nv, dofs):
    urdf = erd_urdf(key)
    assert urdf.is_file(), urdf
    p = cli("validate-dynamics", "--robot", str(urdf), "--data", str(DATA / data),
            *erd_packages(), "--samples", str(SAMPLES), "--json")
    out = json.loads(p.stdout)
    print(f"{key}: M {out['mass_matrix_max_rel_error']:.3e}, accelerations "
          f"{out['acceleration_max_rel_error']:.3e} (abs {out['acceleration_max_abs_error']:.3e})")
    assert out["method"] == "multibody" and out["samples"] == SAMPLES
    assert len(out["coordinates"]) == nv and out["engine_dofs"] == dofs, out
    assert out["mass_matrix_max_rel_error"] <= out["mass_matrix_tolerance"] == 1e-9, out
    assert out["acceleration_max_rel_error"] <= out["acceleration_tolerance"] == 1e-6, out
    flight = out["trajectory"]
    print(f"{key}: 1 s open loop {flight['max_position_error_m']:.3e} m, "
          f"{flight['max_angle_error_rad']:.3e} rad after {flight['distance_travelled_m']:.3f} m")
    assert flight["duration_s"] == 1.0 and flight["distance_travelled_m"] > 0.0, out
    assert out["passed"] is True, out


def test_a_robot_without_its_robot_data_is_refused_naming_the_file(cli):
    """The hextilt's URDF has no robot data file beside it: the engine needs the rotors."""
    urdf = erd_urdf("hextilt")
    p = cli("validate-dynamics", "--robot", str(urdf), *erd_packages(), check=False)
    assert p.returncode == 2, p.stderr
    assert "no robot data file" in p.stderr and "--data FILE" in p.stderr, p.stderr
