"""Batches give the results of the runs one by one, on every backend, and
report a failed task while the others complete."""

import functools
import operator
import pathlib

import numpy as np
import pytest

import humdyn
from humdyn import batch

REPO = pathlib.Path(__file__).resolve().parents[3]
FLIGHT = REPO / "scenarios" / "somersault-flight.toml"

VARIANTS = [
    {"simulation.duration": 0.15, "initial.velocities.root_vz": vz, "initial.velocities.root_wx": wx}
    for vz, wx in [(3.0, 4.0), (4.0, 6.0), (5.0, 2.0)]
]
# a malformed variant among them: a negative duration
BAD = {"simulation.duration": -1.0}


def test_overrides_change_the_run_and_bad_ones_name_their_key():
    slow = humdyn.run_scenario(FLIGHT, {"simulation.duration": 0.1, "initial.velocities.root_vz": 2.0})
    fast = humdyn.run_scenario(FLIGHT, {"simulation.duration": 0.1, "initial.velocities.root_vz": 4.0})
    assert len(slow) == len(fast) == 21
    assert fast["com_z"][-1] > slow["com_z"][-1] + 0.15
    with pytest.raises(ValueError, match="simulation.duration"):
        humdyn.run_scenario(FLIGHT, BAD)
    with pytest.raises(ValueError, match="overrides"):
        humdyn.run_scenario(FLIGHT, {"simulation.duration": object()})


def compare(runs, reference):
    assert [r.ok for r in runs] == [True, True, False, True]
    for r, ref in zip([runs[0], runs[1], runs[3]], reference):
        assert r.value.columns == ref.columns
        assert np.array_equal(r.value.data, ref.data), "bit-identical to the run one by one"
    assert "simulation.duration" in runs[2].error and "-1.0" in runs[2].error


@pytest.fixture(scope="module")
def reference():
    return [humdyn.run_scenario(FLIGHT, v) for v in VARIANTS]


def test_serial_and_local_batches_equal_the_runs_one_by_one(reference):
    tasks = VARIANTS[:2] + [BAD] + VARIANTS[2:]
    compare(batch.scenarios(FLIGHT, tasks, backend="serial", progress=False), reference)
    compare(batch.scenarios(FLIGHT, tasks, backend="local", workers=2, progress=False), reference)
    with pytest.raises(ValueError, match="backend"):
        batch.map(len, [], backend="slurm")


def test_a_ray_batch_equals_the_runs_one_by_one(reference, tmp_path):
    ray_tmp = tmp_path
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        tasks = VARIANTS[:2] + [BAD] + VARIANTS[2:]
        compare(batch.scenarios(FLIGHT, tasks, backend="ray", progress=False), reference)
        # models cross the wire too (pickled as their description); the
        # function must be importable on the workers
        models = [humdyn.human(1.75, 70.0), humdyn.human(1.6, 55.0), humdyn.Model.from_urdf(REPO / "models" / "romeo_small.urdf")]
        q = models[0].pose("standing")
        done = batch.map(operator.methodcaller("gravity", q), models, backend="ray", progress=False)
        assert [d.ok for d in done] == [True, True, False]
        for d, m in zip(done[:2], models):
            assert np.array_equal(d.value, m.gravity(q))
        assert "q: expected shape" in done[2].error
        # a malformed scenario file among the inputs: reported, the others complete
        broken = pathlib.Path(ray_tmp) / "broken.toml"
        broken.write_text("[body]\nhuman = { height = 9.0, mass = 70.0, sex = \"male\" }\n")
        short = {"simulation.duration": 0.05}
        runs = batch.map(functools.partial(humdyn.run_scenario, overrides=short), [FLIGHT, broken, FLIGHT],
                         backend="ray", progress=False)
        assert [r.ok for r in runs] == [True, False, True]
        assert "broken.toml" in runs[1].error and "height" in runs[1].error
        assert np.array_equal(runs[0].value.data, humdyn.run_scenario(FLIGHT, short).data)
    finally:
        ray.shutdown()
