#!/usr/bin/env python3
"""Writes scenarios/square-dance-walking-step-dae.toml: paper 001's walking
step as a forward simulation of the 55-dof body in body coordinates with
Gear's BDF, following the key frames of
scenarios/square-dance-walking-step.toml (the prescribed step).

Usage: tools/walking_step_dae.py HUMDYN_BINARY
  Runs the prescribed scenario with HUMDYN_BINARY (`humdyn run`) into a
  temporary folder, reads its timeseries.csv and writes the forward
  scenario beside it. Needs numpy.

What it takes from the prescribed run (the rest is the prescribed
scenario's key frames, copied):
- the root's path: root_x, root_y, root_z at the key frames' times, the
  forward progress as a constant rate (`advance`) on top of periodic
  frames, the whole path lowered by DROP (the compliant soles sink under
  the weight, and the prescribed placement rolls the foot on a rocker that
  sits up to 2 cm below the heel's contact point at heel strike: lowered by
  2 cm, both feet touch the ground at t = 0 as the prescribed frame has
  them);
- the initial state: every coordinate at t = 0 (the root lowered by
  DROP), and the rates by a second-order one-sided difference of the first
  three frames (the root's angular velocity from the quaternion's rate, in
  the pelvis frame, its linear velocity turned into the pelvis frame).
"""
import csv
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
PRESCRIBED = ROOT / "scenarios" / "square-dance-walking-step.toml"
OUT = ROOT / "scenarios" / "square-dance-walking-step-dae.toml"
DROP = 0.02  # m
FRAMES = 50


def table(path):
    rows = [l for l in path.read_text().splitlines() if not l.startswith("#")]
    r = list(csv.reader(rows))
    data = np.array([[float(x) if x else np.nan for x in row] for row in r[1:]])
    return {n: data[:, i] for i, n in enumerate(r[0])}


def rotation(q):
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def product(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def inline(d):
    return "{ " + ", ".join(f"{k} = {v:.6f}" for k, v in d.items()) + " }"


def frames(name, x):
    return f"{name} = [" + ", ".join(f"{v:.5f}" for v in x) + "]"


def main():
    binary = sys.argv[1]
    text = PRESCRIBED.read_text()
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([binary, "run", str(PRESCRIBED), "-o", out], check=True, capture_output=True)
        c = table(pathlib.Path(out) / "timeseries.csv")
    t = c["time"]
    dt = t[1] - t[0]
    period = float(text.split("period = ")[1].split()[0])
    times = np.arange(FRAMES) * period / FRAMES
    rate = (np.interp(period, t, c["root_x"]) - c["root_x"][0]) / period

    def d0(x):
        return (-3 * x[0] + 4 * x[1] - x[2]) / (2 * dt)

    names = list(c)[1:39]  # the configuration: root_x ... ankle_l
    q0 = {n: c[n][0] for n in names}
    q0["root_z"] -= DROP
    quat = lambda i: np.array([c[k][i] for k in ("root_qw", "root_qx", "root_qy", "root_qz")])
    rate_q = (-3 * quat(0) + 4 * quat(1) - quat(2)) / (2 * dt)
    omega = 2 * product(quat(0) * np.array([1, -1, -1, -1]), rate_q)[1:]
    linear = rotation(quat(0)).T @ np.array([d0(c[k]) for k in ("root_x", "root_y", "root_z")])
    v0 = dict(zip(["root_wx", "root_wy", "root_wz", "root_vx", "root_vy", "root_vz"], [*omega, *linear]))
    v0.update({n: d0(c[n]) for n in names[7:]})
    key_frames = text[text.index("[motion.keyframes.coordinates]") : text.index("[simulation]")]
    key_frames = key_frames.split("\n", 1)[1].strip()
    root = [
        frames("root_x", np.interp(times, t, c["root_x"]) - rate * times),
        frames("root_y", np.interp(times, t, c["root_y"])),
        frames("root_z", np.interp(times, t, c["root_z"]) - DROP),
    ]
    OUT.write_text(
        TEMPLATE.format(
            q0=inline(q0),
            v0=inline(v0),
            period=period,
            rate=f"{rate:.5f}",
            times=", ".join(f"{x:.4f}" for x in times),
            root="\n".join(root),
            key_frames=key_frames,
            drop=DROP,
            speed_lo=0.9 * rate,
            speed_hi=1.1 * rate,
        )
    )
    print(f"wrote {OUT}")


TEMPLATE = '''# written by tools/walking_step_dae.py from square-dance-walking-step.toml
description = """
Paper 001's walking step done the paper's way: a forward simulation of the
full 17-segment body with its 55 degrees of freedom (Euler-angle joints,
the spine's spring-damper joints and the waist's spring included), written
in body coordinates with Lagrange multipliers and integrated by Gear's
variable-order, variable-step BDF. A computed-torque controller (8 Hz error
dynamics, within 500 N·m) makes the joints follow the key frames of
square-dance-walking-step.toml (the hips, knees, ankles and the pelvis's
angles); weak root residual actuators (1 kN/m, 3 kN·m/rad) keep the pelvis
near the prescribed run's path, lowered by {drop} m (tools/walking_step_dae.py) —
outside help, reported with the results. The feet stand on compliant ground
(a shoe's law). The initial state is the prescribed run's at t = 0. The
joint limits are off: the key frames' stance knee hyperextends to −4.7°,
past the table's 0°, and the computed-torque law would cancel the limit's
force anyway. The report overlays the prescribed run (inverse dynamics with
the ground reactions estimated) in the comparison figure, and
summary.json's comparison states the differences.
"""
expected = """
The supporting hip rises and falls by some 4.5 cm, with two lows in the
cycle, as the prescribed step's does: the Fig. 3 curve's shape within
3 mm RMS of the prescribed one, the whole curve 1.3 cm lower (the path's
2 cm less what the soles sink). The body walks at the prescribed speed,
always on at least one foot. The ground reactions are a tracked motion's,
not a measured gait's: the run starts with the left sole sunk into the
ground (2.3 body weights for the first instants, the path being 2 cm
lower than the prescribed one it starts from), the right heel takes the
load by 0.14 s, and with the legs held to their key frames the left heel
strike peaks at some 1.6 body weights (1.4 in the prescribed step); the
joint moments follow, and the residual actuators give some 50 N and
50 N·m RMS.
"""

[body]
human = {{ height = 1.75, mass = 70.0, sex = "male", variants = ["euler"] }}

[initial]
pose = "standing"
coordinates = {q0}
velocities = {v0}

[forces]
damping = true
limits = false

[actuation]
law = "computed-torque"
frequency = 8.0
damping_ratio = 1.0
max_torque = 500.0
residuals = {{ stiffness = [1e3, 3e3], damping = [3e2, 3.4e2] }}

[actuation.reference]
period = {period}
degrees = true
advance = {{ root_x = {rate} }}
times = [{times}]

[actuation.reference.coordinates]
{root}
{key_frames}

[environment]
feet = true
contact = {{ stiffness = 1e5, dissipation = 5.0 }}   # softer than the bare foot's 2.4e5: a shoe

[simulation]
duration = {period}
rate = 200.0
formulation = "body"
integrator = "bdf"
rtol = 1e-6
atol = 1e-8

[output]
compare = "square-dance-walking-step.toml"

[[check]]
name = "the supporting hip's rise and fall over the cycle (m)"
column = "support_hip_height"
statistic = "range"
min = 0.02
max = 0.06

[[check]]
name = "the supporting hip's lows in the cycle (one per step)"
column = "support_hip_height"
statistic = "minima_per_cycle"
min = 2.0
max = 2.0

[[check]]
name = "the Fig. 3 curve's shape: RMS difference of the supporting hip's height from the prescribed step's, about the means (m)"
column = "support_hip_height_centred_rms_difference_m"
statistic = "value"
max = 0.01

[[check]]
name = "always on at least one foot (flight phases: every foot contact open)"
column = "flight_phases"
statistic = "value"
max = 0

[[check]]
name = "the least total vertical ground reaction in single support (body weights)"
column = "single_support_min_vertical_grf_bw"
statistic = "value"
min = 0.1

[[check]]
name = "the prescribed speed within 10 % (mean forward velocity of the pelvis, m/s; prescribed {rate})"
column = "pelvis_com_vx"
statistic = "mean"
min = {speed_lo:.3f}
max = {speed_hi:.3f}

[[check]]
name = "outside help: RMS residual force on the pelvis (N)"
column = "residual_force_rms_n"
statistic = "value"
max = 200.0

[[check]]
name = "the feet stay near the ground's surface (deepest penetration, m)"
column = "max_penetration"
statistic = "max"
max = 0.04
'''

if __name__ == "__main__":
    main()
