#!/usr/bin/env python3
"""ray_sweep.py -- the vertical jump over a range of body masses, on Ray.

Runs scenarios/vertical-jump.toml once per body mass (the same key frames,
the same 400/250 N·m torque limits: heavier bodies saturate them sooner),
spread over a Ray cluster, and plots the jump height — the mass centre's
highest point in flight above where it stood — against the mass.

Usage
-----
    python examples/ray_sweep.py [--address ray://host:10001] [--masses 50 60 70 80 90 100]
                                 [--backend ray|local|serial] [--out jump_height.png]

Needs the humdyn wheel, numpy, matplotlib and (for the default backend)
ray. Without --address a local Ray instance is started.
"""

import argparse
import pathlib

import numpy as np

import humdyn
from humdyn import batch

SCENARIO = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "vertical-jump.toml"


def jump_height(results):
    """Highest mass-centre height with every foot contact open, above the
    first sample's (m); 0 without a flight."""
    feet = [c for c in results.columns if c.startswith("contact_") and c[-2:] in ("_r", "_l")]
    flying = np.all(np.stack([results[c] for c in feet]) == 0, axis=0)
    z = results["com_z"]
    return float(z[flying].max() - z[0]) if flying.any() else 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--address", help="a Ray cluster's address (default: a local instance)")
    ap.add_argument("--masses", type=float, nargs="+", default=[50, 60, 70, 80, 90, 100])
    ap.add_argument("--backend", default="ray", choices=["ray", "local", "serial"])
    ap.add_argument("--out", default="jump_height.png")
    a = ap.parse_args()
    if a.backend == "ray":
        import ray

        ray.init(address=a.address)
    variants = [{"body.human.mass": m} for m in a.masses]
    runs = batch.scenarios(SCENARIO, variants, backend=a.backend)
    heights = []
    for m, r in zip(a.masses, runs):
        if r.ok:
            heights.append(jump_height(r.value))
            print(f"{m:6.1f} kg: jump height {heights[-1]:.3f} m")
        else:
            heights.append(np.nan)
            print(f"{m:6.1f} kg: failed: {r.error}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(a.masses, heights, "o-", color="#c0392b", label="vertical-jump.toml, computed torque ≤ 400 N·m")
    ax.set_xlabel("body mass (kg)")
    ax.set_ylabel("jump height: mass centre above standing (m)")
    ax.set_title("Countermovement jump against body mass (1.75 m)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=150)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
