#!/usr/bin/env python3
"""The overlay figure of docs/inverse.md: the walking trial's ground
reactions estimated from its motion alone against its force plates, and the
sagittal joint moments each gives, the humdyn human scaled to the subject.

Usage: tools/estimated_vs_plates.py [DATA_DIR]
  DATA_DIR defaults to ../shared/data/opensim-gait10dof beside the
  repository. Needs numpy and matplotlib; runs the release binary (built
  first). Writes docs/inverse-estimated-vs-plates.svg and prints the table
  of docs/inverse.md (complete gait cycles: first to last heel strike on
  the plates, as the test `ground_reactions_from_the_motion_alone_follow_the_plates`).
"""
import pathlib
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
DATA = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / ".." / "shared" / "data" / "opensim-gait10dof"
MASS, HEIGHT = 72.6, 1.80
BW = MASS * 9.81


def read(path):
    lines = [l for l in path.read_text().splitlines() if not l.startswith("#")]
    labels = lines[0].split(",")
    d = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    return {k: d[:, i] for i, k in enumerate(labels)}


def agreement(ours, theirs):
    r = np.corrcoef(ours, theirs)[0, 1]
    return r, np.sqrt(np.mean((ours - theirs) ** 2)), np.ptp(ours) / np.ptp(theirs)


def main():
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "humdyn-cli"], cwd=ROOT, check=True)
    exe = ROOT / "target" / "release" / "humdyn"
    human = ["--height", str(HEIGHT), "--mass", str(MASS), "--scale-to", str(DATA / "subject01.osim")]
    mot = str(DATA / "subject01_walk_IK.mot")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        run = lambda args: subprocess.run([str(exe), "inverse", mot, *args, *human], check=True, capture_output=True)
        run(["--grf", str(DATA / "subject01_walk_grf.mot"), "-o", str(tmp / "plates")])
        run(["-o", str(tmp / "estimated")])
        pk, ek = read(tmp / "plates" / "kinetics.csv"), read(tmp / "estimated" / "kinetics.csv")
        pi, ei = read(tmp / "plates" / "inverse_dynamics.csv"), read(tmp / "estimated" / "inverse_dynamics.csv")
    t = pk["time"]
    strikes = []
    for side in ("right", "left"):
        fz = pk[f"{side}_force_z"]
        strikes += [t[k] for k in range(1, len(fz)) if fz[k - 1] < 20 and fz[k] >= 20]
    lo, hi = min(strikes), max(strikes)
    w = (t >= lo) & (t <= hi)
    fig, ax = plt.subplots(4, 3, figsize=(15, 13))
    rows = []
    for i, side in enumerate(("right", "left")):
        for j, (axis, name) in enumerate((("z", "vertical"), ("x", "anterior–posterior"))):
            c = f"{side}_force_{axis}"
            r, rms, _ = agreement(ek[c][w], pk[c][w])
            rows.append(f"| {side} {name} GRF | {r:.3f} | {100 * rms / BW:.2f} % BW | |")
            a = ax[i, j]
            a.plot(t, pk[c] / BW, "k", label="force plates")
            a.plot(t, ek[c] / BW, "r", label="estimated from the motion")
            a.set_title(f"{side} foot, {name} GRF: r {r:.3f}, RMS {100 * rms / BW:.1f} % BW", fontsize=10)
            a.set_ylabel("force (BW)")
        a = ax[i, 2]
        for d, colour in ((pk, "k"), (ek, "r")):
            x = np.where(d[f"{side}_force_z"] > 20, d[f"{side}_point_x"], np.nan)
            a.plot(t, x, colour)
        a.set_title(f"{side} centre of pressure, forward (treadmill; while above 20 N)", fontsize=10)
        a.set_ylabel("x (m)")
    for i, side in enumerate("rl"):
        for j, (joint, name) in enumerate((("hip_flexion", "hip flexion"), ("knee_angle", "knee"), ("ankle_angle", "ankle"))):
            c = f"{joint}_{side}_moment"
            r, rms, p2p = agreement(ei[c][w], pi[c][w])
            pct = 100 * rms / np.ptp(pi[c][w])
            rows.append(f"| {c} | {r:.3f} | {pct:.1f} % of range | {p2p:.2f} |")
            a = ax[2 + i, j]
            a.plot(t, pi[c] / MASS, "k", label="with the force plates")
            a.plot(t, ei[c] / MASS, "r", label="with estimated GRF")
            a.set_title(f"{'right' if side == 'r' else 'left'} {name} moment: r {r:.3f}, RMS {pct:.1f} % of range, range ×{p2p:.2f}", fontsize=10)
            a.set_ylabel("moment (N·m/kg)")
    for a in ax.flat:
        a.axvspan(t[0], lo, color="0.92")
        a.axvspan(hi, t[-1], color="0.92")
        a.set_xlabel("time (s)")
        a.grid(alpha=0.3)
    ax[0, 0].legend(loc="upper right", fontsize=8)
    ax[2, 0].legend(loc="lower left", fontsize=8)
    fig.suptitle(
        "Gait10dof trial, humdyn human scaled to subject01.osim: ground reactions estimated from the motion vs force plates\n"
        f"(grey: outside the complete gait cycles {lo:.2f}–{hi:.2f} s)"
    )
    fig.tight_layout()
    out = ROOT / "docs" / "inverse-estimated-vs-plates.svg"
    fig.savefig(out)
    fig.savefig(pathlib.Path(tempfile.gettempdir()) / "inverse-estimated-vs-plates.png", dpi=60)
    print("| quantity | r | RMS | peak-to-peak ratio |\n|---|---|---|---|")
    print("\n".join(rows))
    print(f"wrote {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
