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

from ._humdyn import Model, __version__, human
from ._humdyn import _run_scenario
from . import batch  # noqa: E402  (after the names it uses)

__all__ = ["Model", "Results", "batch", "human", "run_scenario", "__version__"]


class Results:
    """A run's samples: named columns over time.

    ``results["com_z"]`` is one column (a 1-D array), ``results.columns``
    the names, ``results.data`` the T x len(columns) array, and
    ``results.to_pandas()`` a DataFrame (when pandas is installed).
    """

    def __init__(self, columns, data):
        self.columns = list(columns)
        self.data = data

    def __getitem__(self, name):
        try:
            k = self.columns.index(name)
        except ValueError:
            raise KeyError(f"no column {name!r} (columns: {', '.join(self.columns[:8])}, ...)") from None
        return self.data[:, k]

    def __len__(self):
        return self.data.shape[0]

    def __repr__(self):
        return f"Results({len(self)} samples x {len(self.columns)} columns)"

    def to_pandas(self):
        """The samples as a pandas DataFrame, one column per name."""
        import pandas as pd

        return pd.DataFrame(self.data, columns=self.columns)


def run_scenario(path, overrides=None):
    """Simulates a forward scenario file (as ``humdyn run``) and returns its
    samples as ``Results``. ``overrides`` sets keys of the file by their
    dotted names, e.g. ``{"body.human.mass": 80.0, "simulation.duration": 0.5}``."""
    columns, data = _run_scenario(str(path), overrides)
    return Results(columns, data)
