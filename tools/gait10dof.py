"""What the walking tools read from OpenSim's Gait10dof trial: its storage
files (.mot/.sto, after `endheader`) as columns, and the times where a
force plate's vertical force crosses a level (heel strikes going up,
toe-offs going down)."""
import numpy as np


def read_storage(path):
    """The columns of an OpenSim storage file, by label."""
    lines = path.read_text().splitlines()
    start = next(i for i, l in enumerate(lines) if l.strip() == "endheader") + 1
    names = lines[start].split()
    rows = np.array([[float(x) for x in l.split()] for l in lines[start + 1 :] if l.strip()])
    return {n: rows[:, k] for k, n in enumerate(names)}


def crossings(t, f, up=True, level=20.0):
    """The times where `f` rises above `level` (or, `up` false, falls below)."""
    s = (f > level) if up else (f < level)
    return [t[i] for i in range(1, len(t)) if s[i] and not s[i - 1]]
