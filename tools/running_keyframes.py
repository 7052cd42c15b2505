#!/usr/bin/env python3
"""running_keyframes.py -- the key frames of scenarios/running.toml.

Planar inverse kinematics of a running stride for the Euler-angle human
body, printed as the scenario's `[initial]` and `[actuation.reference]`
tables.

Usage
-----
    humdyn model human --height 1.75 --mass 70 --sex male --variant euler -o human.toml
    humdyn model export human.toml -o human.urdf
    python tools/running_keyframes.py human.urdf

Run it with a Python 3 that has numpy and Pinocchio (`pip install pin`);
Pinocchio only places the joints and sites of the exported model (forward
kinematics), the rest is below.

The stride
----------
Period T, speed v, stance time Ts per foot (the flight of each step lasts
T/2 - Ts). The pelvis moves forward at v (the scenario's `advance`) and up
and down with one cycle per step: in flight ballistically (vertical speed
+-g (T/2 - Ts)/2 at take-off and touchdown), in stance along
z_td - v_z0 (Ts/pi) sin(pi tau/Ts), so that height and vertical speed are
continuous. The right foot (the left runs half a stride behind):

* stance: lands flat, its ankle joint moving back relative to the pelvis
  at v (the foot at rest on the ground); from mid-stance it rolls over the
  metatarsal heads (the midpoint of sites met1_r and met5_r), up to 30 deg
  of plantarflexion at toe-off;
* swing: the ankle returns forward on a cubic Hermite path (leaving at the
  stance's relative velocity -v, landing at 0.6 of it: the foot still moves
  forward at 0.4 v when it lands, within the leg's reach), lifted by
  0.25 sin^2 m, the foot pitched toes-down and flat again at touchdown.

Each frame's hip flexion and knee angle place the ankle joint (Newton's
method on the two angles, the pelvis upright); the ankle angle gives the
foot its pitch, within +-28 deg (the model's limits are +-30). The arms swing with the opposite hip (0.6 of its flexion
about a 25 deg forward mean), the elbows bent 80 deg.
"""

import argparse
import math

import numpy as np
import pinocchio as pin

G = 9.81
# the largest ankle angle the frames ask for, deg (the model's limits: 30)
ANKLE_LIMIT_DEG = 28.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("urdf", help="the Euler-angle human body exported as URDF")
    ap.add_argument("--period", type=float, default=0.70, help="stride time, s")
    ap.add_argument("--speed", type=float, default=2.5, help="running speed, m/s")
    ap.add_argument("--stance", type=float, default=0.22, help="stance time per foot, s")
    ap.add_argument("--touchdown-height", type=float, default=0.885, help="pelvis height at touchdown, m")
    ap.add_argument("--frames", type=int, default=20, help="key frames per stride (even)")
    a = ap.parse_args()
    T, v, Ts, ztd, n = a.period, a.speed, a.stance, a.touchdown_height, a.frames

    m = pin.buildModelFromUrdf(a.urdf, pin.JointModelFreeFlyer())
    d = m.createData()
    q0 = pin.neutral(m)
    pin.forwardKinematics(m, d, q0)
    pin.updateFramePlacements(m, d)
    ankle = m.getJointId("ankle_r")
    a0 = d.oMi[ankle].translation
    h_a = a0[2] - d.oMf[m.getFrameId("heel_r")].translation[2]  # ankle above the sole
    mets = 0.5 * (d.oMf[m.getFrameId("met1_r")].translation + d.oMf[m.getFrameId("met5_r")].translation)
    lever = -(mets[1] - a0[1])  # the metatarsal heads ahead of the ankle (forward is -y)
    vz0 = G * (T / 2 - Ts) / 2

    def pelvis_z(t):
        t = t % (T / 2)
        if t < Ts:
            return ztd - vz0 * (Ts / math.pi) * math.sin(math.pi * t / Ts)
        tau = t - Ts
        return ztd + vz0 * tau - 0.5 * G * tau * tau

    def stance_ankle(tau):
        length = v * Ts
        s = max(0.0, (tau / Ts - 0.5) / 0.5)
        p = math.radians(30 * s * s)
        pivot = length / 2 - v * tau + lever
        return pivot - lever * math.cos(p) + h_a * math.sin(p), lever * math.sin(p) + h_a * math.cos(p), math.degrees(p)

    def foot(t):
        """Right ankle: forward offset from the pelvis, height, foot pitch (deg, + toes down)."""
        t = t % T
        if t < Ts:
            return stance_ankle(t)
        u = (t - Ts) / (T - Ts)
        x0, z0, p0 = stance_ankle(Ts)
        # leaving at the stance's relative velocity -v, landing at 0.6 of it
        # (the foot still moving forward a little: it stays within reach)
        slope = -v * (T - Ts)
        h00, h10, h01, h11 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, -2 * u**3 + 3 * u**2, u**3 - u**2
        x = h00 * x0 + h10 * slope + h01 * (v * Ts / 2) + h11 * 0.6 * slope
        z = z0 * (1 - u) + h_a * u + 0.25 * math.sin(math.pi * u) ** 2
        pitch = p0 * (1 - u) ** 2 + 40 * math.sin(math.pi * u) ** 2 * (1 - u)
        return x, z, pitch

    hip_q = m.joints[m.getJointId("hip_r_1x")].idx_q
    knee_q = m.joints[m.getJointId("knee_r")].idx_q

    def ankle_at(hk):
        q = q0.copy()
        q[hip_q], q[knee_q] = hk
        pin.forwardKinematics(m, d, q)
        p = d.oMi[ankle].translation
        return np.array([-p[1], p[2]])

    def ik(x, z, pitch, guess):
        hk = np.array(guess, dtype=float)
        for _ in range(100):
            r = ankle_at(hk) - [x, z]
            if np.linalg.norm(r) < 1e-12:
                break
            jac = np.column_stack([(ankle_at(hk + e) - ankle_at(hk)) / 1e-7 for e in np.eye(2) * 1e-7])
            step = np.linalg.solve(jac, r)
            hk -= step if np.linalg.norm(step) < 0.3 else step * 0.3 / np.linalg.norm(step)
        if np.linalg.norm(ankle_at(hk) - [x, z]) > 1e-9:
            raise SystemExit(f"the ankle cannot reach ({x:.3f}, {z:.3f}) m: lower --touchdown-height")
        # the ankle within its anatomical range (the model's limits are
        # +-30 deg): the foot's pitch gives way where the path asks more
        ankle_max = math.radians(ANKLE_LIMIT_DEG)
        return hk[0], hk[1], min(ankle_max, max(-ankle_max, math.radians(pitch) - hk[0] - hk[1]))

    times, zs, right = [], [], []
    guess = (-0.5, 0.4)
    for i in range(n):
        t = i * T / n
        x, z, pitch = foot(t)
        h, k, an = ik(x, z - pelvis_z(t), pitch, guess)
        guess = (h, k)
        times.append(round(t, 4))
        zs.append(round(pelvis_z(t), 4))
        right.append([round(math.degrees(c), 2) for c in (h, k, an)])
    half = n // 2
    left = right[half:] + right[:half]
    col = lambda rows, c: [r[c] for r in rows]
    cols = [
        ("hip_r_1x", col(right, 0)), ("hip_l_1x", col(left, 0)),
        ("knee_r", col(right, 1)), ("knee_l", col(left, 1)),
        ("ankle_r", col(right, 2)), ("ankle_l", col(left, 2)),
        ("shoulder_r_1x", [round(0.6 * (h + 25), 2) for h in col(left, 0)]),
        ("shoulder_l_1x", [round(0.6 * (h + 25), 2) for h in col(right, 0)]),
        ("elbow_r_1x", [-80.0] * n), ("elbow_l_1x", [-80.0] * n),
        ("root_x", [0.0] * n), ("root_z", zs),
    ]
    fmt = lambda xs: "[" + ", ".join(f"{x:g}" if x != int(x) else f"{x:.1f}" for x in xs) + "]"
    start = {"root_z": zs[0]}
    start.update({name: round(math.radians(vals[0]), 5) for name, vals in cols if not name.startswith("root")})
    print("[initial]")
    print('pose = "standing"')
    print("coordinates = { " + ", ".join(f"{k} = {v:g}" for k, v in start.items()) + " }")
    print(f"velocities = {{ root_vy = {-v:g}, root_vz = {-round(vz0, 4):g} }}")
    print()
    print("[actuation.reference]")
    print(f"times = {fmt(times)}")
    print(f"period = {T:g}")
    print("degrees = true")
    print(f"advance = {{ root_x = {v:g} }}")
    print("[actuation.reference.coordinates]")
    for name, vals in cols:
        print(f"{name} = {fmt(vals)}")


if __name__ == "__main__":
    main()
