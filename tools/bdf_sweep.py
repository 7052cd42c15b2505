#!/usr/bin/env python3
"""Gear's method on the 55-dof human from random states: every run must finish.

Runs `humdyn simulate` on the human body (1.75 m, 70 kg, male) with the
BDF integrator for each seed of --random-initial, formulation (body,
reduced), joint limits (on, off) and relative tolerance, 0.5 s each, and
prints every failure; with limits off it also compares the two
formulations' mass centres (m) and each run's energy drift (relative, with
--no-damping). The CLI test
`gears_method_in_body_coordinates_runs_through_the_states_where_its_steps_collapsed`
holds a subset of it.

    tools/bdf_sweep.py [--seeds 1-50] [--rtol 1e-6,1e-10] [--bin target/release/humdyn]

Needs a release build of the CLI (`cargo build --release -p humdyn-cli`).
"""

import argparse
import csv
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def read(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header = rows[0]
    return header, [[float(x) for x in r] for r in rows[1:]]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="1-50", help="a range a-b or a list a,b,c")
    ap.add_argument("--rtol", default="1e-6,1e-10", help="comma-separated relative tolerances")
    ap.add_argument("--duration", default="0.5")
    ap.add_argument("--bin", default="target/release/humdyn")
    a = ap.parse_args()
    if "-" in a.seeds:
        lo, hi = (int(x) for x in a.seeds.split("-"))
        seeds = list(range(lo, hi + 1))
    else:
        seeds = [int(x) for x in a.seeds.split(",")]
    rtols = a.rtol.split(",")
    work = Path(tempfile.mkdtemp(prefix="bdf_sweep_"))
    model = work / "human.toml"
    subprocess.run([a.bin, "model", "human", "--height", "1.75", "--mass", "70", "--sex", "male", "-o", str(model)],
                   check=True, capture_output=True)
    failures, runs = [], 0
    worst_com = {r: 0.0 for r in rtols}
    worst_energy = {r: 0.0 for r in rtols}
    start = time.time()
    for seed in seeds:
        for rtol in rtols:
            atol = f"{float(rtol) * 1e-2:g}"
            for limits in (True, False):
                outs = {}
                for formulation in ("body", "reduced"):
                    out = work / f"{formulation}.csv"
                    cmd = [a.bin, "simulate", str(model), "--formulation", formulation, "--integrator", "bdf",
                           "--rtol", rtol, "--atol", atol, "--rate", "100", "--random-initial", str(seed),
                           "--duration", a.duration, "-o", str(out)]
                    if not limits:
                        cmd += ["--no-limits", "--no-damping"]
                    runs += 1
                    p = subprocess.run(cmd, capture_output=True, text=True)
                    if p.returncode != 0:
                        msg = (p.stderr.strip().splitlines() or ["(no message)"])[-1]
                        failures.append(f"seed {seed} rtol {rtol} limits {'on' if limits else 'off'} {formulation}: {msg}")
                        continue
                    outs[formulation] = read(out)
                if not limits and len(outs) == 2:
                    (h, b), (h2, r) = outs["body"], outs["reduced"]
                    for c in ("com_x", "com_y", "com_z"):
                        i, j = h.index(c), h2.index(c)
                        worst_com[rtol] = max(worst_com[rtol], max(abs(x[i] - y[j]) for x, y in zip(b, r)))
                    for hdr, rows in outs.values():
                        e = hdr.index("total_energy")
                        drift = max(abs(row[e] - rows[0][e]) for row in rows) / abs(rows[0][e])
                        worst_energy[rtol] = max(worst_energy[rtol], drift)
        print(f"seed {seed}: {len(failures)} failures so far, {time.time() - start:.0f} s", file=sys.stderr)
    for f in failures:
        print("FAIL", f)
    print(f"{runs} runs, {len(failures)} failed")
    for r in rtols:
        print(f"rtol {r}, limits off: mass centres of the two formulations within {worst_com[r]:.2e} m, "
              f"energy drift at most {worst_energy[r]:.2e} (relative)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
