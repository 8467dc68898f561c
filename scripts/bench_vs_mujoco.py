#!/usr/bin/env python3
"""Time one 1 ms physics step of the same world in MuJoCo and in uam's Rapier engine.

The MuJoCo world is built here from `robot/aerial_manipulator.urdf` and
`robot/aerial_manipulator.toml` (every number is read from them, none is repeated):
- every URDF link is a body, fixed joints weld (a jointless child body), the quadrotor's
  `base_link` is the floating root (a free joint);
- the fingers are coupled by their URDF `<mimic>` relation (a joint equality);
- robot geoms collide with the payload and the environment only, never with each other
  (uam's collision groups);
- the ground (a 100 m x 100 m slab, top at z = 0), the stand (3 cm x 3 cm pillar up to 0.5 m)
  and the 150 g, 4 cm payload cube resting on it, as in `crates/uam-sim/benches/engine.rs`;
- friction 0.8 everywhere, a 1 ms step, gravity 9.81 m/s^2 (from the robot data);
- the four rotors as thrust actuators at their hubs (with their drag torque about z_b), the arm
  joints as torque motors, the gripper as a saturated PD servo on each finger (kp 2000 N/m,
  kd 20 N s/m, +-4 N: uam's `[gripper]` defaults).

The two states are those of the criterion benches `engine_step_flying` (gripper open, no
payload) and `engine_step_grasping` (gripper closed on the payload on its stand), at the same
q0 with hover thrusts and zero joint torques. Each is warmed up for 200 steps; then
`mujoco.rollout` (a C loop over `mj_step`, no Python per step) advances `--steps` steps from
that warmed state (250 steps, the criterion bench's window), `--repeats` times; the median,
minimum and maximum time per step are printed.
The Rapier numbers come from `cargo bench -p uam-sim --bench engine` (criterion's estimates
and their confidence intervals), run by this script unless `--no-cargo` is given; a second
table compares the fastest window of each engine (Rapier's from the `engine_steps` example,
the same windows), which is what survives a machine busy with other work.

    python3 -m venv .venv && .venv/bin/pip install mujoco numpy
    .venv/bin/python scripts/bench_vs_mujoco.py

MuJoCo runs with its defaults otherwise (Euler integrator, Newton solver, pyramidal cones);
its contact stiffness is `solref = (0.002, 1)`, the stiffest its 1 ms step admits (uam: 240 Hz).
"""
import argparse
import math
import os
import re
import statistics
import subprocess
import sys
import time
import tomllib
import xml.etree.ElementTree as ET

import numpy as np
import mujoco
from mujoco import rollout

ROBOT, OBJECT, ENVIRONMENT = 1, 2, 4

# The benches' initial state (crates/uam-sim/benches/engine.rs): the tool point at the cube's
# centre with theta1 = 1.2708.
Q0 = [0.0, 0.045805088114434206, 0.6980773240669513, 0.0, 0.0, 0.0, 1.2708, 0.0]
STAND_TOP = (0.0, 0.0, 0.5)
STAND_WIDTH = (0.03, 0.03)
PAYLOAD_MASS, PAYLOAD_SIZE = 0.15, 0.04
FRICTION = 0.8
GRIP = dict(force=4.0, kp=2000.0, kd=20.0, open=0.015)


def floats(s, n=3):
    v = [float(x) for x in (s or " ".join(["0"] * n)).split()]
    return v


def mat_from_rpy(rpy):
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def quat_of(m):
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(m, dtype=float).reshape(9))
    return q


def fmt(v):
    return " ".join(f"{x:.17g}" for x in v)


def origin_attrs(el):
    o = el.find("origin")
    xyz = floats(o.get("xyz") if o is not None else None)
    rpy = floats(o.get("rpy") if o is not None else None)
    return xyz, rpy


def robot_mjcf(urdf_path, data_path):
    """MJCF body tree of the robot (base_link with a free joint), actuators and equality."""
    urdf = ET.parse(urdf_path).getroot()
    data = tomllib.load(open(data_path, "rb"))
    links = {l.get("name"): l for l in urdf.findall("link")}
    joints = urdf.findall("joint")
    children = {}
    for j in joints:
        children.setdefault(j.find("parent").get("link"), []).append(j)

    def body_xml(name, indent):
        link = links[name]
        pad = " " * indent
        out = []
        inertial = link.find("inertial")
        if inertial is not None:
            xyz, rpy = origin_attrs(inertial)
            i = inertial.find("inertia")
            ixx, iyy, izz, ixy, ixz, iyz = (
                float(i.get(k)) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
            )
            tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
            r = mat_from_rpy(rpy)
            t = r @ tensor @ r.T  # the inertia in the link frame's axes
            full = [t[0, 0], t[1, 1], t[2, 2], t[0, 1], t[0, 2], t[1, 2]]
            out.append(
                f'{pad}<inertial pos="{fmt(xyz)}" '
                f'mass="{inertial.find("mass").get("value")}" fullinertia="{fmt(full)}"/>'
            )
        for c in link.findall("collision"):
            xyz, rpy = origin_attrs(c)
            g = c.find("geometry")[0]
            if g.tag == "box":
                size = [x / 2 for x in floats(g.get("size"))]
                kind = "box"
            elif g.tag == "cylinder":
                size = [float(g.get("radius")), float(g.get("length")) / 2]
                kind = "cylinder"
            elif g.tag == "sphere":
                size = [float(g.get("radius"))]
                kind = "sphere"
            else:
                raise SystemExit(f"link {name}: collision {g.tag} not supported")
            out.append(
                f'{pad}<geom type="{kind}" size="{fmt(size)}" pos="{fmt(xyz)}" '
                f'quat="{fmt(quat_of(mat_from_rpy(rpy)))}" contype="{ROBOT}" '
                f'conaffinity="{OBJECT | ENVIRONMENT}" friction="{FRICTION} 0.005 0.0001" '
                f'mass="0"/>'
            )
        for j in children.get(name, []):
            child = j.find("child").get("link")
            xyz, rpy = origin_attrs(j)
            out.append(
                f'{pad}<body name="{child}" pos="{fmt(xyz)}" quat="{fmt(quat_of(mat_from_rpy(rpy)))}">'
            )
            kind = j.get("type")
            if kind in ("revolute", "prismatic"):
                axis = floats(j.find("axis").get("xyz"))
                lim = j.find("limit")
                out.append(
                    f'{pad}  <joint name="{j.get("name")}" type="{"hinge" if kind == "revolute" else "slide"}" '
                    f'axis="{fmt(axis)}" range="{lim.get("lower")} {lim.get("upper")}" limited="true" '
                    f'damping="0" armature="0"/>'
                )
            out.extend(body_xml(child, indent + 2))
            out.append(f"{pad}</body>")
        return out

    base = "base_link"
    body = [f'    <body name="{base}" pos="0 0 0">', '      <freejoint name="root"/>']
    body += body_xml(base, 6)
    # Rotor hubs as sites for the thrust actuators.
    for r in data["rotors"]["rotor"]:
        body.append(f'      <site name="{r["name"]}" pos="{fmt(r["position"])}"/>')
    body.append("    </body>")

    actuators = []
    for r in data["rotors"]["rotor"]:
        # Thrust along z_b at the hub and drag torque -spin * (k_m / k_f) * F about z_b.
        gamma = -r["spin"] * r["k_m"] / r["k_f"]
        actuators.append(
            f'    <motor name="{r["name"]}" site="{r["name"]}" gear="0 0 1 0 0 {gamma:.17g}"/>'
        )
    movable = [j for j in joints if j.get("type") in ("revolute", "prismatic")]
    fingers = data["gripper"]["joints"]
    for j in movable:
        if j.get("name") in fingers:
            actuators.append(
                f'    <position name="{j.get("name")}_servo" joint="{j.get("name")}" '
                f'kp="{GRIP["kp"]}" kv="{GRIP["kd"]}" forcelimited="true" '
                f'forcerange="{-GRIP["force"]} {GRIP["force"]}"/>'
            )
        else:
            actuators.append(f'    <motor name="{j.get("name")}_motor" joint="{j.get("name")}"/>')
    equality = []
    for j in movable:
        m = j.find("mimic")
        if m is not None:
            mult, off = float(m.get("multiplier", 1)), float(m.get("offset", 0))
            equality.append(
                f'    <joint joint1="{j.get("name")}" joint2="{m.get("joint")}" '
                f'polycoef="{off} {mult} 0 0 0"/>'
            )
    return "\n".join(body), "\n".join(actuators), "\n".join(equality), data


def world_xml(urdf_path, data_path, with_payload):
    body, actuators, equality, data = robot_mjcf(urdf_path, data_path)
    g = data["gravity"]
    env = (
        f'    <geom name="ground" type="box" size="50 50 0.05" pos="0 0 -0.05" '
        f'contype="{ENVIRONMENT}" conaffinity="{ROBOT | OBJECT}" friction="{FRICTION} 0.005 0.0001"/>'
    )
    if with_payload:
        h = STAND_TOP[2]
        s = PAYLOAD_SIZE / 2
        env += (
            f'\n    <geom name="stand" type="box" size="{STAND_WIDTH[0] / 2} {STAND_WIDTH[1] / 2} {h / 2}" '
            f'pos="{STAND_TOP[0]} {STAND_TOP[1]} {h / 2}" contype="{ENVIRONMENT}" '
            f'conaffinity="{ROBOT | OBJECT}" friction="{FRICTION} 0.005 0.0001"/>'
            f'\n    <body name="payload" pos="{STAND_TOP[0]} {STAND_TOP[1]} {h + s}">'
            f'\n      <freejoint name="payload"/>'
            f'\n      <inertial pos="0 0 0" mass="{PAYLOAD_MASS}" '
            f'diaginertia="{fmt([PAYLOAD_MASS * PAYLOAD_SIZE**2 / 6] * 3)}"/>'
            f'\n      <geom type="box" size="{s} {s} {s}" mass="0" contype="{OBJECT}" '
            f'conaffinity="{ROBOT | ENVIRONMENT}" friction="{FRICTION} 0.005 0.0001"/>'
            f"\n    </body>"
        )
    return f"""<mujoco model="uam_vs_mujoco">
  <compiler angle="radian" autolimits="true" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 {-g}"/>
  <default><geom solref="0.002 1"/></default>
  <worldbody>
{env}
{body}
  </worldbody>
  <actuator>
{actuators}
  </actuator>
  <equality>
{equality}
  </equality>
</mujoco>
"""


def rot_zyx(psi, theta, phi):
    return mat_from_rpy((phi, theta, psi))


def initial_state(model, data, urdf_path, data_path, closed):
    mujoco.mj_resetData(model, data)
    root = model.joint("root")
    a = root.qposadr[0]
    data.qpos[a : a + 3] = Q0[0:3]
    data.qpos[a + 3 : a + 7] = quat_of(rot_zyx(*Q0[3:6]))
    data.qpos[model.joint("joint_1").qposadr[0]] = Q0[6]
    data.qpos[model.joint("joint_2").qposadr[0]] = Q0[7]
    opening = 0.0 if closed else GRIP["open"]
    for f in ("finger_left_joint", "finger_right_joint"):
        data.qpos[model.joint(f).qposadr[0]] = opening
    # Hover: the rotors' allocation of the total weight (thrust only, no torque).
    total_mass = sum(model.body_mass[model.body(b).id] for b in range(model.nbody)
                     if model.body(b).name not in ("world", "payload"))
    robot_data = tomllib.load(open(data_path, "rb"))
    rotors = robot_data["rotors"]["rotor"]
    w = np.zeros((4, 4))
    for j, r in enumerate(rotors):
        x, y, _ = r["position"]
        w[:, j] = [1.0, y, -x, -r["spin"] * r["k_m"] / r["k_f"]]
    f = np.linalg.solve(w, [total_mass * robot_data["gravity"], 0, 0, 0])
    ctrl = np.zeros(model.nu)
    for j, r in enumerate(rotors):
        ctrl[model.actuator(r["name"]).id] = f[j]
    target = -0.012 if closed else GRIP["open"]  # closing drives towards the lower limit
    for fname in ("finger_left_joint", "finger_right_joint"):
        ctrl[model.actuator(f"{fname}_servo").id] = target
    data.ctrl[:] = ctrl
    mujoco.mj_forward(model, data)
    return ctrl


def time_mujoco(xml, closed, steps, repeats, urdf_path, data_path):
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    ctrl = initial_state(model, data, urdf_path, data_path, closed)
    for _ in range(200):
        mujoco.mj_step(model, data)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    controls = np.tile(ctrl, (steps, 1))
    per_step = []
    with rollout.Rollout(nthread=0) as r:
        r.rollout(model, data, state, controls)  # warm the caches
        for _ in range(repeats):
            t = time.perf_counter()
            r.rollout(model, data, state, controls)
            per_step.append((time.perf_counter() - t) / steps)
    # What the state looks like after the window (contacts, drift), for the record.
    mujoco.mj_setState(model, data, state, spec)
    for _ in range(steps):
        mujoco.mj_step(model, data)
    return per_step, data.ncon, model.nv


UNITS = {"ns": 1e-3, "µs": 1.0, "us": 1.0, "ms": 1e3, "s": 1e6}


def criterion(root, filter_):
    env = dict(os.environ)
    env.setdefault("CARGO_TARGET_DIR", os.path.join(root, "target"))
    cmd = ["cargo", "bench", "-p", "uam-sim", "--bench", "engine", "--", filter_]
    print("$", " ".join(cmd), file=sys.stderr)
    out = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        sys.stderr.write(out.stderr)
        raise SystemExit("cargo bench failed")
    found = {}
    pat = re.compile(r"^(\S+)\s*\n?\s*time:\s*\[([\d.]+) (\S+) ([\d.]+) (\S+) ([\d.]+) (\S+)\]", re.M)
    for m in pat.finditer(out.stdout):
        lo, mid, hi = (float(m.group(i)) * UNITS[m.group(i + 1)] for i in (2, 4, 6))
        found[m.group(1)] = (lo, mid, hi)
    return found


def rapier_minimum(root, windows):
    """Minimum and median us per period over `windows` windows (the `engine_steps` example)."""
    found = {}
    for state in ("flying", "grasping"):
        cmd = ["cargo", "run", "--quiet", "--release", "-p", "uam-sim", "--example",
               "engine_steps", "--", state, str(windows)]
        print("$", " ".join(cmd), file=sys.stderr)
        out = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
        if out.returncode != 0:
            sys.stderr.write(out.stderr)
            raise SystemExit("cargo run --example engine_steps failed")
        m = re.search(r"min ([\d.]+) us, median ([\d.]+) us", out.stdout)
        found[f"engine_step_{state}"] = (float(m.group(1)), float(m.group(2)))
    return found


def main():
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--urdf", default=os.path.join(here, "robot/aerial_manipulator.urdf"))
    ap.add_argument("--steps", type=int, default=250, help="steps per timed window (the bench's WINDOW)")
    ap.add_argument("--repeats", type=int, default=200)
    ap.add_argument("--no-cargo", action="store_true", help="MuJoCo only")
    ap.add_argument("--print-xml", action="store_true")
    a = ap.parse_args()
    data_path = os.path.splitext(a.urdf)[0] + ".toml"
    print(f"MuJoCo {mujoco.__version__}, {os.cpu_count()} CPUs, load average "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    results = {}
    for name, closed in (("engine_step_flying", False), ("engine_step_grasping", True)):
        xml = world_xml(a.urdf, data_path, with_payload=closed)
        if a.print_xml:
            print(xml)
        per_step, ncon, nv = time_mujoco(xml, closed, a.steps, a.repeats, a.urdf, data_path)
        us = [x * 1e6 for x in per_step]
        results[name] = (min(us), statistics.median(us), max(us))
        print(f"mujoco {name}: median {statistics.median(us):.2f} us/step "
              f"[min {min(us):.2f}, max {max(us):.2f}] over {a.repeats} x {a.steps} steps "
              f"(nv = {nv}, {ncon} contacts at the end)")
    if a.no_cargo:
        return
    rapier = criterion(here, "engine_step")
    print()
    print("MuJoCo: median of the windows [min, max]; Rapier: criterion's estimate [95 % interval]")
    print(f"{'state':<22} {'MuJoCo us':>14} {'Rapier us':>14} {'Rapier/MuJoCo':>14}")
    for name, (lo, mid, hi) in results.items():
        if name not in rapier:
            print(f"{name:<22} {mid:>14.2f} {'(missing)':>14}")
            continue
        rlo, rmid, rhi = rapier[name]
        print(f"{name:<22} {mid:>14.2f} {rmid:>14.2f} {rmid / mid:>14.2f}")
        print(f"{'':<22} {f'[{lo:.2f}, {hi:.2f}]':>14} {f'[{rlo:.2f}, {rhi:.2f}]':>14}")
    # On a busy machine the medians carry the load; the fastest window of each is the least
    # disturbed estimate of the engine itself.
    best = rapier_minimum(here, a.repeats)
    print()
    print(f"fastest 250-step window of {a.repeats} (the least disturbed by other load)")
    print(f"{'state':<22} {'MuJoCo us':>14} {'Rapier us':>14} {'Rapier/MuJoCo':>14}")
    for name, (lo, mid, hi) in results.items():
        rmin, _ = best[name]
        print(f"{name:<22} {lo:>14.2f} {rmin:>14.2f} {rmin / lo:>14.2f}")


if __name__ == "__main__":
    main()
