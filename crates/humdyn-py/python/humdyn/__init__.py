"""humdyn: dynamics of human bodies and humanoid robots, from Python.

Models (``Model.from_urdf``, ``Model.from_file``, ``human``), the
algorithms on float64 numpy arrays (``rnea``, ``nle``, ``gravity``,
``crba``, ``aba``, ``jacobian``, ``com``, energies), their batch forms over
whole trials (``rnea_batch``, ``aba_batch``: no Python loop, the GIL
released), and forward scenario runs (``run_scenario``). Arrays are
checked: a wrong shape, dtype or a NaN raises ``ValueError`` naming the
argument, what was expected (nq or nv) and what was found. Every returned
array is an owned copy.
"""

from os import PathLike
from typing import Mapping, Optional, Sequence, Union

import numpy as np

from ._humdyn import Model, __version__, human
from ._humdyn import _inverse_dynamics, _run_scenario, _simulate
from . import batch  # noqa: E402  (after the names it uses)

__all__ = ["InverseDynamics", "Model", "Results", "batch", "human", "inverse_dynamics", "run_scenario", "simulate", "__version__"]


class Results:
    """A run's samples: named columns over time.

    ``results["com_z"]`` is one column (a 1-D array), ``results.columns``
    the names, ``results.data`` the T x len(columns) array, and
    ``results.to_pandas()`` a DataFrame (when pandas is installed).
    """

    def __init__(self, columns: Sequence[str], data: np.ndarray):
        self.columns = list(columns)
        self.data = data

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            k = self.columns.index(name)
        except ValueError:
            raise KeyError(f"no column {name!r} (columns: {', '.join(self.columns[:8])}, ...)") from None
        return self.data[:, k]

    def __len__(self) -> int:
        return self.data.shape[0]

    def __repr__(self):
        return f"Results({len(self)} samples x {len(self.columns)} columns)"

    def to_pandas(self):
        """The samples as a pandas DataFrame, one column per name."""
        import pandas as pd

        return pd.DataFrame(self.data, columns=self.columns)


def run_scenario(path: Union[str, PathLike], overrides: Optional[Mapping[str, object]] = None) -> Results:
    """Simulates a forward scenario file (as ``humdyn run``) and returns its
    samples as ``Results``. ``overrides`` sets keys of the file by their
    dotted names, e.g. ``{"body.human.mass": 80.0, "simulation.duration": 0.5}``."""
    columns, data = _run_scenario(str(path), overrides)
    return Results(columns, data)


def simulate(model: Model, q0: np.ndarray, v0: np.ndarray, duration: float = 1.0, rate: float = 100.0,
             formulation: str = "reduced", integrator: str = "bdf", rtol: float = 1e-6, atol: float = 1e-8,
             damping: bool = True, limits: bool = True) -> Results:
    """Simulates ``model`` from ``q0`` (nq,) and ``v0`` (nv,) under its joint
    springs, damping and limits (no contacts, no actuation: use a scenario
    file for those) for ``duration`` s, sampled at ``rate`` per s; returns
    the samples as ``Results`` (the columns of ``humdyn simulate``). The
    simulation runs without the GIL."""
    columns, data = _simulate(model, q0, v0, duration, rate, formulation, integrator, rtol, atol, damping, limits)
    return Results(columns, data)


class InverseDynamics:
    """An inverse-dynamics solution: ``generalized`` (``<coordinate>_moment``
    N·m or ``_force`` N), ``kinematics``, ``reactions``, ``kinetics`` (each
    ``Results``), ``residuals`` (the root residual's RMS and peak, N and
    N·m, and the body weight), ``notes``, ``model`` (the body in words),
    ``mass_kg``, ``grf`` (``measured``, ``estimated`` or ``none``) and
    ``comparison`` (per column of the ``compare`` file: the largest and RMS
    differences, the RMS as % of its range and the correlation; ``None``
    without one) — what ``humdyn inverse`` writes."""

    def __init__(self, tables, residuals, notes, info):
        for name, (columns, data) in tables:
            setattr(self, name, Results(columns, data))
        self.residuals = dict(residuals)
        self.notes = list(notes)
        self.model = info["model"]
        self.mass_kg = info["mass_kg"]
        self.grf = info["grf"]
        self.comparison = info.get("comparison")

    def __repr__(self):
        return f"InverseDynamics({len(self.generalized)} frames, residual force RMS {self.residuals['force_rms_n']:.2f} N)"


Path = Union[str, PathLike]


def inverse_dynamics(motion: Path, grf: Optional[Path] = None, loads: Optional[Path] = None,
                     model: Optional[Path] = None, height: Optional[float] = None, mass: Optional[float] = None,
                     sex: str = "male", filter: str = "butterworth", cutoff: float = 6.0, order: int = 2,
                     scale_to: Optional[Path] = None, grf_cutoff: Optional[float] = None,
                     compare: Optional[Path] = None) -> "InverseDynamics":
    """Inverse dynamics of a recorded trial, as ``humdyn inverse`` (the same
    request, the same results): ``motion`` an OpenSim coordinate file or a
    BVH file (retargeted onto the human body), ``grf`` its force plates
    (``loads`` the ExternalLoads .xml; ``grf_cutoff`` Hz low-passes them),
    and either ``model`` (.osim, or a humdyn human .toml) or ``height`` and
    ``mass`` (the generic human body, scaled to the segment lengths of
    ``scale_to``, an .osim model or a .trc marker trial; ground reactions
    estimated without ``grf``). ``filter``: ``butterworth`` (``cutoff`` Hz,
    ``order``), ``opensim`` or ``none``. ``compare``: another tool's
    generalized forces (.sto). Returns an ``InverseDynamics``."""
    opt = lambda p: None if p is None else str(p)
    return InverseDynamics(*_inverse_dynamics(str(motion), opt(grf), opt(loads), opt(model), height, mass, sex,
                                              filter, cutoff, order, opt(scale_to), grf_cutoff, opt(compare)))
