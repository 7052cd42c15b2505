"""The humdyn Python package against the Rust engine's own identities and
against Pinocchio on the shipped models."""

import pathlib
import pickle

import numpy as np
import pytest

import humdyn

REPO = pathlib.Path(__file__).resolve().parents[3]
MODELS = REPO / "models"


@pytest.fixture(scope="module")
def body():
    return humdyn.human(1.75, 70.0, "male")


def random_state(model, rng, scale=0.3):
    """A configuration near the neutral one (quaternions normalised) and
    random rates and accelerations."""
    q = model.neutral()
    names = model.q_names
    for k, n in enumerate(names):
        if not n.endswith(("_qw", "_qx", "_qy", "_qz")):
            q[k] += scale * rng.standard_normal()
    for k, n in enumerate(names):
        if n.endswith("_qw"):
            quat = q[k : k + 4] + 0.2 * rng.standard_normal(4)
            q[k : k + 4] = quat / np.linalg.norm(quat)
    return q, rng.standard_normal(model.nv), rng.standard_normal(model.nv)


def test_a_model_tells_its_sizes_and_names(body):
    assert (body.nq, body.nv, body.nbodies) == (68, 55, 18)
    assert len(body.q_names) == body.nq and len(body.v_names) == body.nv
    assert body.joint("knee_r")["nv"] == 1
    assert abs(body.total_mass - 70.0) < 1e-9
    with pytest.raises(ValueError, match="no joint `knee`"):
        body.joint("knee")


def test_inverse_and_forward_dynamics_agree_with_the_mass_matrix(body):
    rng = np.random.default_rng(7)
    for _ in range(5):
        q, v, a = random_state(body, rng)
        tau = body.rnea(q, v, a)
        h = body.crba(q)
        assert h.shape == (body.nv, body.nv) and np.allclose(h, h.T, atol=1e-12)
        np.testing.assert_allclose(tau, h @ a + body.nle(q, v), atol=1e-9)
        np.testing.assert_allclose(body.aba(q, v, tau), a, atol=1e-8)
        np.testing.assert_allclose(body.gravity(q), body.nle(q, np.zeros(body.nv)), atol=1e-12)
        assert body.kinetic_energy(q, v) == pytest.approx(0.5 * v @ h @ v, rel=1e-10)


def test_the_coupled_model_is_rnea_less_the_chains_reactions(body):
    # paper 000's eq 12: without reactions it is RNEA; feet carrying the
    # weight leave the standing body's root nothing to carry
    assert body.chain_names == ["trunk", "leg_r", "leg_l", "arm_r", "arm_l"]
    rng = np.random.default_rng(9)
    q, v, a = random_state(body, rng)
    np.testing.assert_allclose(body.coupled_model(q, v, a), body.rnea(q, v, a), atol=1e-9)
    q, z = body.pose("standing"), np.zeros(body.nv)
    half = [0.0, 0.0, 70.0 * 9.81 / 2]
    tau = body.coupled_model(q, z, z, {"leg_r": (half, [0.0, 0.0, 0.0]), "leg_l": (half, [0.0, 0.0, 0.0])})
    assert abs(tau[5]) < 1e-9 and abs(body.rnea(q, z, z)[5] - 70.0 * 9.81) < 1e-9
    with pytest.raises(ValueError, match="no chain `leg`"):
        body.coupled_model(q, z, z, {"leg": (half, half)})
    with pytest.raises(ValueError, match=r'reactions\["leg_r"\].force: expected shape \(3,\)'):
        body.coupled_model(q, z, z, {"leg_r": ([1.0, 2.0], half)})


def test_batch_forms_equal_the_calls_one_by_one(body):
    rng = np.random.default_rng(3)
    states = [random_state(body, rng) for _ in range(20)]
    q, v, a = (np.array([s[k] for s in states]) for k in range(3))
    tau = body.rnea_batch(q, v, a)
    assert tau.shape == (20, body.nv)
    for k in range(20):
        assert np.array_equal(tau[k], body.rnea(q[k], v[k], a[k]))
    h = body.nle_batch(q, v)
    for k in range(20):
        assert np.array_equal(h[k], body.nle(q[k], v[k]))
    acc = body.aba_batch(q, v, tau)
    for k in range(20):
        assert np.array_equal(acc[k], body.aba(q[k], v[k], tau[k]))


def test_wrong_shapes_dtypes_and_values_name_the_argument(body):
    q, v = body.pose("standing"), np.zeros(body.nv)
    cases = [
        (lambda: body.rnea(q[:-1], v, v), r"q: expected shape \(68,\) \(nq = 68\), got \(67,\)"),
        (lambda: body.rnea(q, np.zeros(body.nq), v), r"v: expected shape \(55,\) \(nv = 55\), got \(68,\)"),
        (lambda: body.rnea(q, v, v.astype(np.float32)), "a: expected dtype float64, got float32"),
        (lambda: body.rnea(q, v, np.arange(body.nv)), "a: expected dtype float64, got int64"),
        (lambda: body.nle(q, np.full(body.nv, np.nan)), "v: entry 0 is NaN"),
        (lambda: body.crba(q.reshape(1, -1)), r"q: expected shape \(68,\).*got \(1, 68\)"),
        (lambda: body.rnea("q", v, v), "q: expected a float64 numpy array, got str"),
        (lambda: body.rnea_batch(np.tile(q, (3, 1)), np.zeros((2, body.nv)), np.zeros((3, body.nv))), r"v: expected shape \(3, 55\)"),
        (lambda: body.jacobian(q, "nose"), "frame: no frame `nose`"),
        (lambda: body.jacobian(q, "heel_r", "global"), "reference: expected"),
        (lambda: body.pose("sitting"), "no pose `sitting`"),
        (lambda: humdyn.human(9.0, 70.0), "height"),
        (lambda: humdyn.human(1.7, 70.0, "x"), "sex"),
    ]
    for call, message in cases:
        with pytest.raises(ValueError, match=message):
            call()
    bad = q.copy()
    bad[3:7] = [2.0, 0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="quaternion"):
        body.rnea(bad, v, v)
    with pytest.raises(OSError, match="no such file"):
        humdyn.Model.from_file("no/such/model.urdf")
    # lists of numbers are taken as float64 arrays
    assert np.array_equal(body.gravity(list(q)), body.gravity(q))


def test_models_survive_pickling(body):
    again = pickle.loads(pickle.dumps(body))
    q, v, a = random_state(body, np.random.default_rng(1))
    assert again.nq == body.nq and again.q_names == body.q_names
    assert np.array_equal(again.rnea(q, v, a), body.rnea(q, v, a))


def test_returned_arrays_are_owned_copies(body):
    q = body.pose("standing")
    q[0] = 5.0
    assert body.pose("standing")[0] != 5.0


@pytest.mark.parametrize("name", ["simple_humanoid.urdf", "romeo_small.urdf"])
def test_dynamics_agree_with_pinocchio(name):
    pin = pytest.importorskip("pinocchio")
    path = MODELS / name
    model = humdyn.Model.from_urdf(path, floating=True)
    pm = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    pd = pm.createData()
    # the layouts' free joint (quaternion order, velocity frames) by the
    # converters; the revolute joints matched by name (the two libraries
    # order a tree's branches differently)
    names = model.v_names
    order = [names.index(pm.names[j]) for j in range(2, pm.njoints)]
    to_pin = lambda x, n0: np.concatenate([x[:n0], x[n0:][np.array(order) - 6]])
    rng = np.random.default_rng(11)
    worst = {"rnea": 0.0, "crba": 0.0, "aba": 0.0}
    for _ in range(5):
        q, v, a = random_state(model, rng)
        pq, pv, pa, _ = model.to_pinocchio(q, v, a)
        pq, pv, pa = to_pin(pq, 7), to_pin(pv, 6), to_pin(pa, 6)
        tau = model.rnea(q, v, a)
        ptau = to_pin(model.to_pinocchio(q, v, None, tau)[3], 6)
        worst["rnea"] = max(worst["rnea"], np.abs(pin.rnea(pm, pd, pq, pv, pa) - ptau).max())
        np.testing.assert_allclose(pin.aba(pm, pd, pq, pv, ptau), pa, atol=1e-8)
        worst["aba"] = max(worst["aba"], np.abs(pin.aba(pm, pd, pq, pv, ptau) - pa).max())
        # the mass matrices, as quadratic forms of the same velocity
        hp = pin.crba(pm, pd, pq)
        hp = np.triu(hp) + np.triu(hp, 1).T
        worst["crba"] = max(worst["crba"], abs(pv @ hp @ pv - v @ model.crba(q) @ v))
        # and back: the layout converters are inverse to each other
        bq, bv, ba, _ = model.from_pinocchio(*model.to_pinocchio(q, v, a)[:3])
        np.testing.assert_allclose(bq, q, atol=1e-14)
        np.testing.assert_allclose(bv, v, atol=1e-13)
        np.testing.assert_allclose(ba, a, atol=1e-12)
    print(f"{name}: within {worst} of Pinocchio")
    assert worst["rnea"] < 1e-8 and worst["crba"] < 1e-9 and worst["aba"] < 1e-8


def test_inverse_dynamics_agrees_with_mujoco():
    mujoco = pytest.importorskip("mujoco")
    import sys

    sys.path.insert(0, str(REPO / "tools"))
    from mujoco_bench import load_model  # the URDF read as the timing comparison reads it

    path = MODELS / "simple_humanoid.urdf"
    model = humdyn.Model.from_urdf(path, floating=True)
    m, _, balanced = load_model(str(path), True, False)
    assert not balanced
    # no contacts, limits, springs or dampers: the rigid-body dynamics alone
    flags = ["mjDSBL_CONTACT", "mjDSBL_LIMIT", "mjDSBL_SPRING", "mjDSBL_DAMPER", "mjDSBL_PASSIVE", "mjDSBL_CONSTRAINT"]
    for f in flags:
        if hasattr(mujoco.mjtDisableBit, f):
            m.opt.disableflags |= int(getattr(mujoco.mjtDisableBit, f))
    m.dof_armature[:] = 0.0
    d = mujoco.MjData(m)
    # MuJoCo's hinge joints matched to humdyn's velocity coordinates by name
    hinges = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    dof = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j): m.jnt_dofadr[j] for j in hinges}
    qadr = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j): m.jnt_qposadr[j] for j in hinges}
    names = model.v_names
    rng = np.random.default_rng(13)
    worst = 0.0
    for _ in range(5):
        q, v, a = random_state(model, rng)
        mq, mv, ma, _ = model.to_mujoco(q, v, a)
        qpos, qvel, qacc = np.zeros(m.nq), np.zeros(m.nv), np.zeros(m.nv)
        qpos[:7], qvel[:6], qacc[:6] = mq[:7], mv[:6], ma[:6]
        for n, k in dof.items():
            i = names.index(n)
            qvel[k], qacc[k] = mv[i], ma[i]
            qpos[qadr[n]] = mq[i + 1]  # humdyn's q has the quaternion's extra entry before the joints
        d.qpos[:], d.qvel[:], d.qacc[:] = qpos, qvel, qacc
        mujoco.mj_inverse(m, d)
        tau = model.to_mujoco(q, v, a, model.rnea(q, v, a))[3]
        worst = max(worst, np.abs(d.qfrc_inverse[:6] - tau[:6]).max())
        for n, k in dof.items():
            worst = max(worst, abs(d.qfrc_inverse[k] - tau[names.index(n)]))
    print(f"simple_humanoid.urdf: inverse dynamics within {worst:.2e} of MuJoCo's")
    assert worst < 1e-8


def test_jacobians_mass_centres_and_energies_agree_with_pinocchio():
    pin = pytest.importorskip("pinocchio")
    path = MODELS / "simple_humanoid.urdf"
    model = humdyn.Model.from_urdf(path, floating=True)
    pm = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    pd = pm.createData()
    order = [model.v_names.index(pm.names[j]) for j in range(2, pm.njoints)]
    rng = np.random.default_rng(21)
    worst = {"jacobian": 0.0, "com": 0.0, "kinetic": 0.0, "potential": 0.0}
    compared = 0
    for _ in range(5):
        q, v, _ = random_state(model, rng)
        pq, pv, _, _ = model.to_pinocchio(q, v)
        perm = lambda x, n0: np.concatenate([x[:n0], x[n0:][np.array(order) - 6]])
        pq, pv = perm(pq, 7), perm(pv, 6)
        pin.forwardKinematics(pm, pd, pq, pv)
        pin.updateFramePlacements(pm, pd)
        pin.computeJointJacobians(pm, pd, pq)
        for frame in ["r_ankle", "l_ankle", "torso", "RARM_LINK2"]:
            compared += 1
            jp = pin.getFrameJacobian(pm, pd, pm.getFrameId(frame), pin.LOCAL_WORLD_ALIGNED)
            jh = model.jacobian(q, frame)  # rows (ω, v); Pinocchio's rows (v, ω)
            jh = np.vstack([jh[3:], jh[:3]])
            # both map the same velocity to the same frame motion
            worst["jacobian"] = max(worst["jacobian"], np.abs(jp @ pv - jh @ v).max())
        worst["com"] = max(worst["com"], np.abs(pin.centerOfMass(pm, pd, pq) - model.com(q)).max())
        worst["kinetic"] = max(worst["kinetic"], abs(pin.computeKineticEnergy(pm, pd, pq, pv) - model.kinetic_energy(q, v)))
        pe = pin.computePotentialEnergy(pm, pd, pq)
        worst["potential"] = max(worst["potential"], abs(pe - model.potential_energy(q)))
    print(f"simple_humanoid.urdf: within {worst} of Pinocchio ({compared} frame Jacobians)")
    assert compared == 20
    assert worst["jacobian"] < 1e-12 and worst["com"] < 1e-13
    assert worst["kinetic"] < 1e-10 and worst["potential"] < 1e-9


def test_a_scenario_runs_and_its_columns_are_named():
    results = humdyn.run_scenario(REPO / "scenarios" / "somersault-flight.toml")
    assert len(results) == 161
    z = results["com_z"]
    t = results["time"]
    # the mass centre's ballistic height (the expected outcome of the file)
    v0 = (z[1] - z[0]) / (t[1] - t[0])
    assert z.max() > z[0] + 0.5
    with pytest.raises(KeyError, match="no column"):
        results["nope"]
    pd = pytest.importorskip("pandas")
    frame = results.to_pandas()
    assert isinstance(frame, pd.DataFrame) and list(frame.columns) == results.columns
    assert np.array_equal(frame["com_z"].to_numpy(), z)
    assert np.isfinite(v0)


def test_a_conservative_simulation_keeps_its_energy(body):
    q = body.pose("standing")
    rng = np.random.default_rng(5)
    v = 0.3 * rng.standard_normal(body.nv)
    run = humdyn.simulate(body, q, v, duration=0.5, rate=50, rtol=1e-10, atol=1e-10, damping=False, limits=False)
    e = run["total_energy"]
    assert len(run) == 26
    assert np.abs(e - e[0]).max() < 1e-6 * abs(e[0])
    with pytest.raises(ValueError, match="integrator"):
        humdyn.simulate(body, q, v, integrator="euler")
    with pytest.raises(ValueError, match=r"v0: expected shape \(55,\)"):
        humdyn.simulate(body, q, q)


def data_dir():
    """The shared walking trial ($HUMDYN_DATA/opensim-gait10dof, else
    ../shared/data/opensim-gait10dof beside the repository), as the Rust
    tests find it: skipped when absent, except under CI (CI set, not empty,
    0 or false), where the data are present by contract and the test fails."""
    import os

    base = pathlib.Path(os.environ["HUMDYN_DATA"]) if os.environ.get("HUMDYN_DATA") else REPO.parent / "shared" / "data"
    d = base / "opensim-gait10dof"
    if (d / "subject01.osim").is_file():
        return d
    if os.environ.get("CI", "") not in ("", "0", "false"):
        pytest.fail(f"the walking trial is not at {d} (CI has it by contract; set HUMDYN_DATA)")
    pytest.skip(f"the walking trial is not at {d} (set HUMDYN_DATA)")


def humdyn_command():
    """The `humdyn` command, built by `cargo test --release` (which CI runs
    first): skipped when absent, except under CI, where it fails."""
    import os
    import shutil

    exe = REPO / "target" / "release" / "humdyn"
    if exe.is_file():
        return exe
    found = shutil.which("humdyn")
    if found is not None:
        return pathlib.Path(found)
    if os.environ.get("CI", "") not in ("", "0", "false"):
        pytest.fail(f"the humdyn command is not at {exe} (CI builds it with cargo test --release)")
    pytest.skip("the humdyn command is not built (cargo build --release -p humdyn-cli)")


def bvh_walk():
    """A BVH file of a walk-like motion on the usual joint names: legs,
    spine and arms, 1 s at 60 Hz, centimetres."""
    limbs = [("LeftUpLeg", (9, 0, 0), ["LeftLeg", "LeftFoot"]), ("RightUpLeg", (-9, 0, 0), ["RightLeg", "RightFoot"]),
             ("Spine", (0, 10, 0), ["Spine1", "Neck", "Head"]), ("LeftArm", (18, 0, 0), ["LeftForeArm", "LeftHand"]),
             ("RightArm", (-18, 0, 0), ["RightForeArm", "RightHand"])]
    text = ["HIERARCHY", "ROOT Hips", "{", "OFFSET 0 0 0",
            "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"]
    names = []
    for first, offset, rest in limbs:
        down = 25 if ("Arm" in first or "Spine" in first) else -42
        chain = [first] + rest
        for k, name in enumerate(chain):
            o = offset if k == 0 else (0, down, 0)
            text += [f"JOINT {name}", "{", "OFFSET %g %g %g" % o, "CHANNELS 3 Zrotation Xrotation Yrotation"]
            names.append(name)
        text += ["End Site", "{", f"OFFSET 0 {down / 4} 5", "}"] + ["}"] * len(chain)
    text += ["}", "MOTION", "Frames: 61", "Frame Time: 0.0166667"]
    for f in range(61):
        w = 2 * np.pi * f / 60
        row = [0.0, 95 + 2 * np.cos(2 * w), 100 * f / 60, 0.0, 0.0, 0.0]
        for n in names:
            side = 1 if n.startswith("Left") else -1
            x = (25 * side * np.sin(w) if n.endswith("UpLeg") else -30 * (1 - np.cos(w + side)) if n.endswith("Leg")
                 else -20 * side * np.sin(w) if n.endswith("Arm") else -15 if n.endswith("ForeArm") else 0.0)
            row += [0.0, x, 0.0]
        text.append(" ".join(f"{v:.4f}" for v in row))
    return "\n".join(text) + "\n"


def read_csv(path):
    """A CSV humdyn wrote: its labels and its rows (`# ` header lines skipped)."""
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    return lines[0].split(","), np.array([[float(x) for x in line.split(",")] for line in lines[1:]])


@pytest.mark.parametrize("case", ["subject", "scaled", "bvh"])
def test_one_trial_through_both_front_ends_gives_the_same_numbers(case, tmp_path):
    # the command and the function build one engine request: the same
    # tables to the bit (the CSVs hold round-trip digits), residuals, notes,
    # ground kind and comparison
    import json
    import subprocess

    d = data_dir()
    exe = humdyn_command()
    mot, grf = d / "subject01_walk_IK.mot", d / "subject01_walk_grf.mot"
    if case == "subject":
        kwargs = dict(grf=grf, model=d / "subject01.osim", filter="opensim", compare=d / "subject01_walk_ID.sto")
        flags = ["--grf", grf, "--model", d / "subject01.osim", "--filter", "opensim", "--compare",
                 d / "subject01_walk_ID.sto"]
    elif case == "scaled":
        kwargs = dict(grf=grf, height=1.8, mass=72.6, sex="male", scale_to=d / "subject01_static.trc",
                      grf_cutoff=6.0)
        flags = ["--grf", grf, "--height", "1.8", "--mass", "72.6", "--sex", "male", "--scale-to",
                 d / "subject01_static.trc", "--grf-cutoff", "6"]
    else:
        # a BVH walk-like motion on the usual joint names (1 s at 60 Hz, cm)
        mot = tmp_path / "walk.bvh"
        mot.write_text(bvh_walk())
        kwargs = dict(height=1.75, mass=70.0, filter="none")
        flags = ["--height", "1.75", "--mass", "70", "--filter", "none"]
    out = tmp_path / "out"
    subprocess.run([str(exe), "inverse", str(mot), *map(str, flags), "-o", str(out)], check=True,
                   capture_output=True)
    sol = humdyn.inverse_dynamics(mot, **kwargs)
    for table, file in [("generalized", "inverse_dynamics.csv"), ("reactions", "reactions.csv"),
                        ("kinetics", "kinetics.csv")]:
        labels, rows = read_csv(out / file)
        ours = getattr(sol, table)
        assert labels == ours.columns, table
        assert np.array_equal(rows, ours.data), f"{case}: {table} differs"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["notes"] == sol.notes
    assert summary["model"] == sol.model and summary["mass_kg"] == sol.mass_kg
    assert summary["grf"]["kind"] == sol.grf
    assert summary["residual"]["force_rms_n"] == sol.residuals["force_rms_n"]
    assert summary["residual"]["moment_peak_nm"] == sol.residuals["moment_peak_nm"]
    if case == "subject":
        compared = json.loads((out / "comparison.json").read_text())["columns"]
        assert compared.keys() == sol.comparison.keys()
        for label, figures in compared.items():
            for key, value in figures.items():
                assert value == sol.comparison[label][key] or (value is None and np.isnan(sol.comparison[label][key]))
        assert max(c["max_abs_difference"] for c in sol.comparison.values()) < 1e-3
    else:
        assert sol.comparison is None
    print(f"{case}: {len(sol.generalized)} frames, the same numbers from the command and the function")


def test_inverse_dynamics_of_the_walking_trial_matches_opensim():
    d = data_dir()
    sol = humdyn.inverse_dynamics(d / "subject01_walk_IK.mot", grf=d / "subject01_walk_grf.mot",
                                  loads=d / "subject01_walk_grf.xml", model=d / "subject01.osim",
                                  filter="opensim", cutoff=6.0)
    # OpenSim's own inverse dynamics of the same trial
    lines = (d / "subject01_walk_ID.sto").read_text().splitlines()
    start = next(k for k, line in enumerate(lines) if line.strip().lower() == "endheader") + 1
    labels = lines[start].split("\t")
    ref = np.array([[float(x) for x in line.split("\t")] for line in lines[start + 1:] if line.strip()])
    worst = 0.0
    for k, name in enumerate(labels[1:], start=1):
        if name in sol.generalized.columns:
            n = min(len(ref), len(sol.generalized))
            worst = max(worst, np.abs(sol.generalized[name][:n] - ref[:n, k]).max())
    print(f"walking trial: generalized forces within {worst:.2e} of OpenSim's")
    assert worst < 1e-3
    assert sol.residuals["body_weight_n"] > 0
    with pytest.raises(ValueError, match="either model"):
        humdyn.inverse_dynamics(d / "subject01_walk_IK.mot")
    with pytest.raises(ValueError, match="filter"):
        humdyn.inverse_dynamics(d / "subject01_walk_IK.mot", model=d / "subject01.osim", filter="kalman")


def test_a_batch_of_trials_reports_a_malformed_file_and_completes_the_rest(tmp_path):
    import functools

    from humdyn import batch

    d = data_dir()
    broken = tmp_path / "broken.mot"
    broken.write_text("not a storage file\n")
    run = functools.partial(humdyn.inverse_dynamics, model=d / "subject01.osim", filter="opensim")
    done = batch.map(run, [d / "subject01_walk_IK.mot", broken, d / "subject01_walk_IK.mot"], backend="local",
                     workers=2, progress=False)
    assert [r.ok for r in done] == [True, False, True]
    assert "broken.mot" in done[1].error
    assert np.array_equal(done[0].value.generalized.data, done[2].value.generalized.data)


def test_every_function_equals_the_command_line_engine(tmp_path):
    # `humdyn eval` (the Rust command, built by `cargo test --release`) on
    # the same states: the bindings add nothing and lose nothing (to the
    # last bits the states' JSON round trip may move: 1e-12 relative)
    import functools
    import json
    import shutil
    import subprocess

    exe = humdyn_command()
    path = MODELS / "simple_humanoid.urdf"
    model = humdyn.Model.from_urdf(path, floating=True)
    rng = np.random.default_rng(17)
    states = [random_state(model, rng) for _ in range(3)]
    tau = [rng.standard_normal(model.nv) for _ in states]
    file = tmp_path / "states.json"
    file.write_text(json.dumps({"states": [{"q": list(q), "v": list(v), "a": list(a), "tau": list(t)}
                                           for (q, v, a), t in zip(states, tau)]}))
    out = tmp_path / "out.json"
    subprocess.run([str(exe), "eval", str(path), "--floating", "--states", str(file), "-o", str(out)], check=True,
                   capture_output=True)
    results = json.loads(out.read_text())["results"]
    same = functools.partial(np.testing.assert_allclose, rtol=1e-12, atol=1e-12)
    for ((q, v, a), t), r in zip(zip(states, tau), results):
        same(model.rnea(q, v, a), r["rnea"])
        same(model.nle(q, v), r["nle"])
        same(model.gravity(q), r["gravity"])
        same(model.aba(q, v, t), r["aba"])
        same(model.com(q), r["com"])
        same(model.crba(q), np.array(r["mass_matrix"]))
        assert model.kinetic_energy(q, v) == pytest.approx(r["kinetic_energy"], rel=1e-12)
        assert model.potential_energy(q) == pytest.approx(r["potential_energy"], rel=1e-12, abs=1e-12)
