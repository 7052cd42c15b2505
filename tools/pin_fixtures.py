#!/usr/bin/env python3
"""pin_fixtures.py -- reference fixtures from Pinocchio for humdyn's cross-check.

Writes the JSON files read by `crates/humdyn/tests/pinocchio.rs`: for each
model, a few seeded random states and Pinocchio's dynamics at each of them.

Usage
-----
    python tools/pin_fixtures.py --out crates/humdyn/tests/fixtures/pinocchio

Run it with a Python 3 that has numpy and Pinocchio (`pip install pin`,
fixtures committed with Pinocchio 4.1). `--out` is the folder to write
into (created if missing); the URDF models are found relative to this
script (`../models`). `--seed S` changes the master seed (default 20240601).
The output is deterministic for a given seed, numpy and Pinocchio version.

Fixtures
--------
* `simple_humanoid_floating.json`, `romeo_small_floating.json`: the repo's
  URDFs loaded with `pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())`
  (root joint `root_joint`), 12 states each; `romeo_small_fixed.json`: the
  same URDF welded to the world, 4 states.
* `tree_0.json` .. `tree_3.json`: random trees built through Pinocchio's
  model API (`addJoint`, `appendBodyToJoint`), 8 states each, covering the
  joint types both libraries have: RX, RY, RZ, RevoluteUnaligned, RUBX/RUBY/
  RUBZ (unbounded revolute, q = (cos, sin)), PX, PY, PZ,
  PrismaticUnaligned, Spherical, FreeFlyer (at a root and inside the tree),
  Universal, a composite of two RevoluteUnaligned joints (humdyn universal
  with non-perpendicular axes), composites of three RX/RY/RZ joints (all
  twelve Euler sequences, Tait-Bryan and proper) and SphericalZYX (humdyn
  euler "zyx": Pinocchio's q = (z, y, x) angles with R = Rz Ry Rx and
  v = q-dot, checked numerically when this script was written).

Conventions (Pinocchio's, as stored)
------------------------------------
* SI units; gravity (0, 0, -9.81) m/s^2 in the world frame ("gravity").
* Joint order = Pinocchio's model order ("joints", universe excluded), each
  joint with name, Pinocchio type short name, idx_q, nq, idx_v, nv. For a
  URDF, siblings are ordered alphabetically by joint name (urdfdom) and
  fixed joints are merged, so the order differs from humdyn's (depth-first
  in file order): match joints by name.
* Free flyer q = (x, y, z, qx, qy, qz, qw) (child origin in the parent joint
  frame, quaternion child -> parent, scalar last); v = (linear, angular) in
  the child frame; a = d/dt of v's local coordinates; tau = (force, torque)
  in the child frame. Spherical q = (qx, qy, qz, qw), v = child-frame angular
  velocity. Unbounded revolute q = (cos theta, sin theta).
* Per state: q, v, a (uniform [-1, 1]), tau (uniform [-10, 10]) and
    rnea = pin.rnea(q, v, a), nle = pin.nonLinearEffects(q, v),
    gravity = pin.computeGeneralizedGravity(q),
    M = pin.crba(q) with the upper triangle mirrored (full symmetric,
        row-major nested lists),
    aba = pin.aba(q, v, tau),
    com = pin.centerOfMass(q) (bodies moved by joints only: Pinocchio leaves
        out what is welded to the universe),
    com_all = the mass centre of everything, the universe's inertia included
        (humdyn's convention; equals com when nothing is welded to the world),
    joint_placements = data.oMi by joint name,
    body_placements (URDF fixtures) = data.oMf of every BODY frame (one per
        URDF link) by link name.
  A placement is {"R": 3x3 row-major, "t": [x, y, z]}, p_world = R p + t.
  "checks" holds Pinocchio's own residuals |M aba + nle - tau|_inf and
  |rnea - (M a + nle)|_inf.
* Configurations: 1-dof joints uniform within their URDF limits (random-tree
  revolute joints in [-pi, pi], prismatic in [-0.5, 0.5] m); quaternions are
  normalised N(0, 1) 4-vectors with qw >= 0; free-flyer translations uniform
  in [-1, 1]^3 m; Euler middle angles kept 0.35 rad or more away from gimbal
  lock so the mass matrix stays well conditioned.
* Random trees also carry a humdyn-buildable description ("bodies"): name,
  parent body ("world" for a root), joint name, joint {type: "revolute" |
  "prismatic" (with "axis", and "unbounded" for the (cos, sin) joints),
  "universal" (with "axes"), "euler" (with "sequence", e.g. "zxz"),
  "spherical", "free"}, the Pinocchio joint's short name, placement of the
  joint frame in the parent body frame {R, t}, mass (kg), com (m, body
  frame) and inertia about the com (kg m^2, body axes). The bodies are
  listed in a seeded shuffled order (each body's Pinocchio joint index is
  given), so that humdyn's depth-first numbering differs from Pinocchio's
  and the name matching is exercised. Body frames coincide with joint
  frames (bodies appended at the identity).

Floats are written with Python's repr (shortest round-trip: the exact double).
"""

import argparse
import json
import math
import os
import platform
import sys

import numpy as np
import pinocchio as pin

SCHEMA_VERSION = 1
HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)

# ---------------------------------------------------------------- JSON helpers


def _f(x):
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"non-finite value {x}")
    return x


def vec(x):
    return [_f(e) for e in np.asarray(x, dtype=float).ravel()]


def mat(x):
    return [[_f(e) for e in row] for row in np.asarray(x, dtype=float)]


def se3(m):
    return {"R": mat(m.rotation), "t": vec(m.translation)}


# ----------------------------------------------------------- random sampling


def random_quat_xyzw(rng):
    quat = rng.standard_normal(4)
    quat /= np.linalg.norm(quat)
    if quat[3] < 0:
        quat = -quat
    return quat


def random_rotation(rng):
    x, y, z, w = random_quat_xyzw(rng)
    return pin.Quaternion(w, x, y, z).toRotationMatrix()


def random_unit(rng):
    u = rng.standard_normal(3)
    return u / np.linalg.norm(u)


def random_inertia(rng):
    """A physically valid (mass, com, inertia about com): a random box, not
    too light or thin, so that the mass matrix stays well conditioned and
    Pinocchio's ABA is accurate to far better than the test's 1e-9."""
    mass = rng.uniform(1.0, 5.0)
    a, b, c = rng.uniform(0.1, 0.6, 3)
    d = mass / 12.0 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    q = random_rotation(rng)
    inertia = q @ np.diag(d) @ q.T
    inertia = 0.5 * (inertia + inertia.T)        # exactly symmetric
    com = rng.uniform(-0.2, 0.2, 3)
    return mass, com, inertia


# ------------------------------------------------------------- the outputs


def compute_sample(model, data, q, v, a, tau, body_frames):
    rec = {"q": vec(q), "v": vec(v), "a": vec(a), "tau": vec(tau)}
    rec["rnea"] = vec(pin.rnea(model, data, q, v, a))
    nle = pin.nonLinearEffects(model, data, q, v).copy()
    rec["nle"] = vec(nle)
    rec["gravity"] = vec(pin.computeGeneralizedGravity(model, data, q))
    m = pin.crba(model, data, q).copy()
    m = np.triu(m) + np.triu(m, 1).T
    rec["M"] = mat(m)
    ddq = pin.aba(model, data, q, v, tau).copy()
    rec["aba"] = vec(ddq)
    com = pin.centerOfMass(model, data, q).copy()
    rec["com"] = vec(com)
    m_moving = float(data.mass[0])
    i0 = model.inertias[0]
    total = m_moving + i0.mass
    rec["com_all"] = vec((m_moving * com + i0.mass * i0.lever) / total)
    pin.framesForwardKinematics(model, data, q)
    rec["joint_placements"] = {
        model.names[j]: se3(data.oMi[j]) for j in range(1, model.njoints)}
    if body_frames:
        rec["body_placements"] = {
            model.frames[f].name: se3(data.oMf[f]) for f in body_frames}
    tau_id = np.array(rec["rnea"])
    rec["checks"] = {
        "M_aba_plus_nle_minus_tau": _f(np.max(np.abs(m @ ddq + nle - tau))),
        "rnea_minus_M_a_plus_nle": _f(np.max(np.abs(tau_id - (m @ a + nle)))),
    }
    return rec


def joint_table(model):
    return [{
        "name": model.names[j],
        "type": model.joints[j].shortname(),
        "idx_q": int(model.joints[j].idx_q), "nq": int(model.joints[j].nq),
        "idx_v": int(model.joints[j].idx_v), "nv": int(model.joints[j].nv),
    } for j in range(1, model.njoints)]


def header(name, seed):
    return {
        "schema_version": SCHEMA_VERSION,
        "name": name,
        "generator": "tools/pin_fixtures.py",
        "seed": seed,
        "pinocchio_version": pin.__version__,
        "numpy_version": np.__version__,
        "python": platform.python_version(),
    }


def states(model, rng, count, sample_q, scale_tau=10.0):
    for _ in range(count):
        q = sample_q(rng)
        v = rng.uniform(-1.0, 1.0, model.nv)
        a = rng.uniform(-1.0, 1.0, model.nv)
        tau = rng.uniform(-scale_tau, scale_tau, model.nv)
        yield q, v, a, tau


# -------------------------------------------------------------- URDF models


def urdf_sampler(model, unbounded_range=math.pi):
    """Random configurations; joints without limits (continuous) get
    angles in [-unbounded_range, unbounded_range]."""
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit

    def sample(rng):
        q = np.zeros(model.nq)
        for j in range(1, model.njoints):
            jm = model.joints[j]
            k, iq = jm.shortname(), jm.idx_q
            if k == "JointModelFreeFlyer":
                q[iq:iq + 3] = rng.uniform(-1.0, 1.0, 3)
                q[iq + 3:iq + 7] = random_quat_xyzw(rng)
            elif k in ("JointModelRX", "JointModelRY", "JointModelRZ",
                       "JointModelRevoluteUnaligned", "JointModelPX",
                       "JointModelPY", "JointModelPZ",
                       "JointModelPrismaticUnaligned"):
                l, h = float(lo[iq]), float(hi[iq])
                revolute = k.startswith("JointModelR")
                if not (math.isfinite(l) and math.isfinite(h) and l < h):
                    l, h = (-math.pi, math.pi) if revolute else (-0.5, 0.5)
                if not revolute and h - l > 10.0:
                    # humdyn writes "no limit" as +-1e6 m (URDF requires
                    # limits): sample the soft-tissue translations of its
                    # spring joints over centimetres, not kilometres
                    l, h = -0.05, 0.05
                q[iq] = rng.uniform(l, h)
            elif k.startswith("JointModelRUB") or k == \
                    "JointModelRevoluteUnboundedUnaligned":
                th = rng.uniform(-unbounded_range, unbounded_range)
                q[iq:iq + 2] = (math.cos(th), math.sin(th))
            else:
                raise SystemExit(f"joint {model.names[j]!r}: type {k} not handled")
        return q
    return sample


def urdf_fixture(name, rel_path, floating, seed, count, unbounded_range=math.pi, osim=None):
    path = os.path.join(REPO, rel_path)
    if floating:
        model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    else:
        model = pin.buildModelFromUrdf(path)
    data = model.createData()
    rng = np.random.default_rng(seed)
    body_frames = [f for f in range(len(model.frames))
                   if model.frames[f].type == pin.FrameType.BODY]
    out = header(name, seed)
    out["source"] = {"urdf": rel_path, "floating": floating}
    if osim is not None:
        # humdyn checks the model it imports from this OpenSim file (the URDF
        # is humdyn's export of it, which Pinocchio loads)
        out["source"]["osim"] = osim
    out["gravity"] = vec(model.gravity.linear)
    out["total_mass"] = _f(sum(i.mass for i in model.inertias))
    out["universe_mass"] = _f(model.inertias[0].mass)
    out["nq"], out["nv"] = int(model.nq), int(model.nv)
    out["joints"] = joint_table(model)
    out["samples"] = [compute_sample(model, data, *s, body_frames)
                      for s in states(model, rng, count, urdf_sampler(model, unbounded_range))]
    return out


# -------------------------------------------------------------- random trees

EULER = ["xyz", "xzy", "yxz", "yzx", "zxy", "zyx",
         "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"]
TAGS = (["RX", "RY", "RZ", "RU", "RUBX", "RUBY", "RUBZ", "PX", "PY", "PZ",
         "PU", "S", "F", "U", "C2", "SZYX"] + ["E" + s for s in EULER])
AXES = {"X": [1.0, 0.0, 0.0], "Y": [0.0, 1.0, 0.0], "Z": [0.0, 0.0, 1.0]}
PIN_AXIS_JOINT = {"X": pin.JointModelRX, "Y": pin.JointModelRY,
                  "Z": pin.JointModelRZ}


def make_joint(tag, rng):
    """(Pinocchio joint model, humdyn joint description, q sampler)."""
    def angle(r):
        return [r.uniform(-math.pi, math.pi)]

    def euler_angles(proper):
        def s(r):
            q1, q3 = r.uniform(-math.pi, math.pi, 2)
            if proper:   # singular at 0 and pi
                q2 = r.uniform(0.35, math.pi - 0.35) * r.choice([-1.0, 1.0])
            else:        # singular at +-pi/2
                q2 = r.uniform(-math.pi / 2 + 0.35, math.pi / 2 - 0.35)
            return [q1, q2, q3]
        return s

    if tag in ("RX", "RY", "RZ"):
        jm = getattr(pin, "JointModel" + tag)()
        return jm, {"type": "revolute", "axis": AXES[tag[1]]}, angle
    if tag == "RU":
        ax = random_unit(rng)
        return (pin.JointModelRevoluteUnaligned(ax),
                {"type": "revolute", "axis": vec(ax)}, angle)
    if tag.startswith("RUB"):
        jm = getattr(pin, "JointModel" + tag)()

        def s(r):
            th = r.uniform(-math.pi, math.pi)
            return [math.cos(th), math.sin(th)]
        return (jm, {"type": "revolute", "axis": AXES[tag[3]],
                     "unbounded": True}, s)
    if tag in ("PX", "PY", "PZ", "PU"):
        if tag == "PU":
            ax = random_unit(rng)
            jm = pin.JointModelPrismaticUnaligned(ax)
            ax = vec(ax)
        else:
            jm = getattr(pin, "JointModel" + tag)()
            ax = AXES[tag[1]]
        return (jm, {"type": "prismatic", "axis": ax},
                lambda r: [r.uniform(-0.5, 0.5)])
    if tag == "S":
        return (pin.JointModelSpherical(), {"type": "spherical"},
                lambda r: list(random_quat_xyzw(r)))
    if tag == "F":
        return (pin.JointModelFreeFlyer(), {"type": "free"},
                lambda r: list(r.uniform(-1.0, 1.0, 3)) +
                list(random_quat_xyzw(r)))
    if tag == "U":   # Pinocchio's universal joint: perpendicular axes
        a0 = random_unit(rng)
        a1 = np.cross(a0, random_unit(rng))
        a1 /= np.linalg.norm(a1)
        return (pin.JointModelUniversal(a0, a1),
                {"type": "universal", "axes": [vec(a0), vec(a1)]},
                lambda r: list(r.uniform(-math.pi, math.pi, 2)))
    if tag == "C2":  # two revolutes, axes at a random (not small) angle
        a0 = random_unit(rng)
        while True:
            a1 = random_unit(rng)
            if abs(a0 @ a1) < 0.9:
                break
        jm = pin.JointModelComposite()
        jm.addJoint(pin.JointModelRevoluteUnaligned(a0), pin.SE3.Identity())
        jm.addJoint(pin.JointModelRevoluteUnaligned(a1), pin.SE3.Identity())
        return (jm, {"type": "universal", "axes": [vec(a0), vec(a1)]},
                lambda r: list(r.uniform(-math.pi, math.pi, 2)))
    if tag == "SZYX":
        return (pin.JointModelSphericalZYX(),
                {"type": "euler", "sequence": "zyx"}, euler_angles(False))
    if tag.startswith("E"):
        seq = tag[1:]
        jm = pin.JointModelComposite()
        for c in seq.upper():
            jm.addJoint(PIN_AXIS_JOINT[c](), pin.SE3.Identity())
        return (jm, {"type": "euler", "sequence": seq},
                euler_angles(seq[0] == seq[2]))
    raise ValueError(tag)


def tree_fixture(name, roots, tags, seed, count):
    """A random tree: `roots` are the tags of the world's children, `tags`
    those of the other bodies (in creation order)."""
    rng = np.random.default_rng(seed)
    all_tags = list(roots) + list(tags)
    n = len(all_tags)
    parent = []
    for k in range(n):
        if k < len(roots):
            parent.append(-1)
        elif rng.random() < 0.5:
            parent.append(k - 1)              # long chains
        else:
            parent.append(int(rng.integers(0, k)))
    # depth-first preorder (children in creation order): Pinocchio's CRBA
    # needs every subtree's dofs to be contiguous
    children = {k: [c for c in range(n) if parent[c] == k] for k in range(-1, n)}
    order, stack = [], list(reversed(children[-1]))
    while stack:
        k = stack.pop()
        order.append(k)
        stack.extend(reversed(children[k]))

    model = pin.Model()
    model.name = name
    joint_id = {-1: 0}
    bodies, samplers = {}, {}
    for k in order:
        tag = all_tags[k]
        jm, jdesc, sampler = make_joint(tag, rng)
        placement = pin.SE3(random_rotation(rng), rng.uniform(-0.5, 0.5, 3))
        mass, com, inertia = random_inertia(rng)
        jname = f"j{k:02d}_{tag.lower()}"
        jid = model.addJoint(joint_id[parent[k]], jm, placement, jname)
        joint_id[k] = jid
        model.appendBodyToJoint(jid, pin.Inertia(mass, com, inertia),
                                pin.SE3.Identity())
        samplers[jid] = sampler
        bodies[k] = {
            "name": f"body{k:02d}",
            "parent": "world" if parent[k] < 0 else f"body{parent[k]:02d}",
            "joint_name": jname,
            "joint": jdesc,
            "pinocchio_type": model.joints[jid].shortname(),
            "pinocchio_joint_index": int(jid),
            "placement": se3(placement),
            "mass": _f(mass), "com": vec(com), "inertia": mat(inertia),
        }
    data = model.createData()

    def sample_q(r):
        q = np.zeros(model.nq)
        for j in range(1, model.njoints):
            jm = model.joints[j]
            q[jm.idx_q:jm.idx_q + jm.nq] = samplers[j](r)
        return q

    out = header(name, seed)
    out["source"] = {"tree": True}
    out["gravity"] = vec(model.gravity.linear)
    out["total_mass"] = _f(sum(i.mass for i in model.inertias))
    out["universe_mass"] = _f(model.inertias[0].mass)
    out["nq"], out["nv"] = int(model.nq), int(model.nv)
    out["joints"] = joint_table(model)
    shuffled = [bodies[k] for k in rng.permutation(n)]
    out["bodies"] = shuffled
    out["samples"] = [compute_sample(model, data, *s, None)
                      for s in states(model, rng, count, sample_q)]
    return out


def tree_plan(seed):
    """Four trees whose non-root joints include every tag at least once."""
    rng = np.random.default_rng(seed)
    roots = [["F"], ["RU"], ["F"], ["S", "PU"]]
    sizes = [15, 13, 17, 10]
    pool = list(TAGS)
    rng.shuffle(pool)
    pool += list(rng.choice(TAGS, sum(sizes) - len(pool)))
    pool = [str(t) for t in pool]
    perm = rng.permutation(len(pool))
    pool = [pool[i] for i in perm]
    out, k = [], 0
    for r, s in zip(roots, sizes):
        out.append((r, pool[k:k + s]))
        k += s
    return out


# ----------------------------------------------------------------------- main


def write(out_dir, fixture):
    path = os.path.join(out_dir, fixture["name"] + ".json")
    text = json.dumps(fixture, allow_nan=False, separators=(",", ":"))
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(text + "\n")
    os.replace(tmp, path)
    worst = max(max(s["checks"].values()) for s in fixture["samples"])
    print(f"{fixture['name']}: nq={fixture['nq']} nv={fixture['nv']} "
          f"joints={len(fixture['joints'])} samples={len(fixture['samples'])} "
          f"{len(text) / 1024:.0f} KiB, worst Pinocchio self-check "
          f"{worst:.1e}", file=sys.stderr)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="folder to write into")
    ap.add_argument("--seed", type=int, default=20240601)
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    s = args.seed
    fixtures = [
        urdf_fixture("simple_humanoid_floating", "models/simple_humanoid.urdf",
                     True, s + 1, 12),
        urdf_fixture("romeo_small_floating", "models/romeo_small.urdf",
                     True, s + 2, 12),
        urdf_fixture("romeo_small_fixed", "models/romeo_small.urdf",
                     False, s + 3, 4),
        # the human body as humdyn exports it (3-dof joints as revolute
        # chains): the default body, and the Euler-angle, rigid-spine variant
        # whose URDF has exactly the model's own coordinates
        # (its x-y-z revolute chains lock at +-90 deg of the middle angle:
        # anatomical ranges, 1 rad, keep the mass matrix well conditioned)
        urdf_fixture("human_floating", "models/human.urdf", True, s + 4, 8,
                     unbounded_range=1.0),
        urdf_fixture("human_euler_rigid_floating", "models/human_euler_rigid.urdf",
                     True, s + 5, 8),
        # an OpenSim model (slider root, pin and custom joints, rotated offset
        # frames) as humdyn imports it, exported to URDF
        urdf_fixture("osim_legs_fixed", "models/osim_legs.urdf", False, s + 6, 8,
                     osim="models/osim_legs.osim"),
    ]
    for k, (roots, tags) in enumerate(tree_plan(s + 10)):
        fixtures.append(tree_fixture(f"tree_{k}", roots, tags, s + 20 + k, 8))
    covered = {t for _, tags in tree_plan(s + 10) for t in tags}
    missing = set(TAGS) - covered
    if missing:
        raise SystemExit(f"joint types not covered: {sorted(missing)}")
    for f in fixtures:
        write(args.out, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
