#!/usr/bin/env python3
"""overhead.py -- the cost of calling humdyn from Python.

Times, on one model, in one run (ratios, not absolute times, are what this
shared machine can tell):

* `model.rnea(q, v, a)` per call from Python, against Pinocchio's Python
  binding `pin.rnea(model, data, q, v, a)` on the same URDF;
* `model.rnea_batch(Q, V, A)` per sample, against the Rust call's own time
  (`humdyn bench MODEL --json --only rnea`, run here as a subprocess).

Usage
-----
    python crates/humdyn-py/bench/overhead.py models/human.urdf [--humdyn target/release/humdyn]

Needs the humdyn wheel, numpy and Pinocchio (`pip install pin`).
Prints one JSON object.
"""

import argparse
import json
import subprocess
import timeit

import numpy as np

import humdyn


def per_call(f, number):
    """Median over 7 repeats of `number` calls, seconds per call."""
    return float(np.median(timeit.repeat(f, number=number, repeat=7)) / number)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("urdf")
    ap.add_argument("--humdyn", default="target/release/humdyn", help="the humdyn command, for the Rust timing")
    ap.add_argument("--samples", type=int, default=1000, help="samples of the batch")
    a = ap.parse_args()

    import pinocchio as pin

    model = humdyn.Model.from_urdf(a.urdf, floating=True)
    pm = pin.buildModelFromUrdf(a.urdf, pin.JointModelFreeFlyer())
    pd = pm.createData()
    rng = np.random.default_rng(0)
    q = model.neutral()
    v, acc = rng.standard_normal(model.nv), rng.standard_normal(model.nv)
    pq, pv, pa, _ = model.to_pinocchio(q, v, acc)

    out = {"model": a.urdf, "nq": model.nq, "nv": model.nv}
    out["python_rnea_s"] = per_call(lambda: model.rnea(q, v, acc), 2000)
    out["pinocchio_python_rnea_s"] = per_call(lambda: pin.rnea(pm, pd, pq, pv, pa), 2000)
    t = a.samples
    Q, V, A = np.tile(q, (t, 1)), rng.standard_normal((t, model.nv)), rng.standard_normal((t, model.nv))
    out["batch_rnea_per_sample_s"] = per_call(lambda: model.rnea_batch(Q, V, A), 5) / t
    bench = json.loads(
        subprocess.run([a.humdyn, "bench", a.urdf, "--floating", "--json", "--only", "rnea"], check=True,
                       capture_output=True, text=True).stdout
    )
    out["rust_rnea_s"] = bench["results"]["rnea"]["median_ns"] * 1e-9
    out["python_vs_pinocchio_python"] = out["python_rnea_s"] / out["pinocchio_python_rnea_s"]
    out["batch_per_sample_vs_rust"] = out["batch_rnea_per_sample_s"] / out["rust_rnea_s"]
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
