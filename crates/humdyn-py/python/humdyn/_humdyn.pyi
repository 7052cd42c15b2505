"""Type stubs of humdyn's native module. Shapes: nq configuration
coordinates, nv velocity coordinates, T samples; units SI (m, rad, kg, N,
N·m, s). Every array is float64; every returned array is an owned copy."""

from os import PathLike
from typing import Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.NDArray[np.float64], Sequence[float]]
Matrix = npt.NDArray[np.float64]

__version__: str

class Model:
    """A rigid-body model: immutable, shareable across threads, picklable
    (as its TOML description)."""

    @staticmethod
    def from_urdf(path: Union[str, PathLike], floating: bool = False) -> "Model":
        """A URDF file; ``floating`` adds a free root joint."""
    @staticmethod
    def from_file(path: Union[str, PathLike]) -> "Model":
        """A model file by extension: .urdf, .osim or humdyn's .toml."""
    @property
    def nq(self) -> int: ...
    @property
    def nv(self) -> int: ...
    @property
    def nbodies(self) -> int:
        """Bodies, the world included."""
    @property
    def name(self) -> str: ...
    @property
    def total_mass(self) -> float:
        """kg."""
    @property
    def q_names(self) -> list[str]:
        """The nq configuration coordinates' names (``knee_r``, ``root_qw`` ...)."""
    @property
    def v_names(self) -> list[str]:
        """The nv velocity coordinates' names (``root_wx`` ...: free joints' rates in the body frame)."""
    @property
    def body_names(self) -> list[str]: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def frame_names(self) -> list[str]: ...
    def joint(self, name: str) -> dict:
        """``{name, type, nq, nv, idx_q, idx_v, body}``."""
    def neutral(self) -> Matrix:
        """The neutral configuration, shape (nq,)."""
    def pose(self, name: str) -> Matrix:
        """A named configuration (``standing``), shape (nq,)."""
    def rnea(self, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> Matrix:
        """Inverse dynamics τ (nv,), N·m or N, from q (nq,), v (nv,), a (nv,)."""
    def nle(self, q: ArrayLike, v: ArrayLike) -> Matrix:
        """Bias forces and gravity h(q, v) = RNEA(q, v, 0), shape (nv,)."""
    def gravity(self, q: ArrayLike) -> Matrix:
        """Gravity torques g(q), shape (nv,)."""
    def crba(self, q: ArrayLike) -> Matrix:
        """The joint-space inertia matrix H(q), shape (nv, nv), symmetric."""
    def aba(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike) -> Matrix:
        """Forward dynamics a = H⁻¹(τ − h), shape (nv,)."""
    def com(self, q: ArrayLike) -> Matrix:
        """The mass centre, world, m, shape (3,)."""
    def kinetic_energy(self, q: ArrayLike, v: ArrayLike) -> float:
        """J."""
    def potential_energy(self, q: ArrayLike) -> float:
        """Gravity and joint springs, J."""
    def jacobian(self, q: ArrayLike, frame: str, reference: str = "local_world_aligned") -> Matrix:
        """The frame's Jacobian, shape (6, nv), rows angular then linear;
        reference ``world``, ``local`` or ``local_world_aligned``."""
    @property
    def chain_names(self) -> list[str]:
        """The kinematic chains (paper 000's trunk, legs and arms for the human body)."""
    def coupled_model(self, q: ArrayLike, v: ArrayLike, a: ArrayLike,
                      reactions: Optional[dict[str, tuple[ArrayLike, ArrayLike]]] = None) -> Matrix:
        """Eq 12: τ = H a + h − Σ J_iᵀ φ_i, shape (nv,); reactions maps a chain name to
        (force N, moment N·m about the end segment's mass centre), world axes, each (3,)."""
    def rnea_batch(self, q: Matrix, v: Matrix, a: Matrix) -> Matrix:
        """τ for every sample: q (T, nq), v and a (T, nv) → (T, nv); no GIL (the inputs are read
        in place: do not write to them from another thread during the call)."""
    def nle_batch(self, q: Matrix, v: Matrix) -> Matrix:
        """h for every sample: q (T, nq), v (T, nv) → (T, nv); no GIL."""
    def aba_batch(self, q: Matrix, v: Matrix, tau: Matrix) -> Matrix:
        """a for every sample: q (T, nq), v and tau (T, nv) → (T, nv); no GIL."""
    def to_pinocchio(self, q: ArrayLike, v: Optional[ArrayLike] = None, a: Optional[ArrayLike] = None,
                     tau: Optional[ArrayLike] = None) -> tuple[Matrix, Optional[Matrix], Optional[Matrix], Optional[Matrix]]:
        """(q, v, a, tau) in Pinocchio's layout (quaternion (x, y, z, w), free joint (v, ω) local); joints not reordered."""
    def from_pinocchio(self, q: ArrayLike, v: Optional[ArrayLike] = None, a: Optional[ArrayLike] = None,
                       tau: Optional[ArrayLike] = None) -> tuple[Matrix, Optional[Matrix], Optional[Matrix], Optional[Matrix]]:
        """The inverse of to_pinocchio."""
    def to_mujoco(self, q: ArrayLike, v: Optional[ArrayLike] = None, a: Optional[ArrayLike] = None,
                  tau: Optional[ArrayLike] = None) -> tuple[Matrix, Optional[Matrix], Optional[Matrix], Optional[Matrix]]:
        """(qpos, qvel, qacc, qfrc) in MuJoCo's layout (quaternion (w, x, y, z), free joint linear velocity world, angular body); a needs v."""
    def from_mujoco(self, q: ArrayLike, v: Optional[ArrayLike] = None, a: Optional[ArrayLike] = None,
                    tau: Optional[ArrayLike] = None) -> tuple[Matrix, Optional[Matrix], Optional[Matrix], Optional[Matrix]]:
        """The inverse of to_mujoco."""
    def to_toml(self) -> str:
        """The model as humdyn's lossless TOML model file."""

def human(height: float, mass: float, sex: str = "male", variants: Optional[Sequence[str]] = None) -> Model:
    """The 17-segment human body: stature m, mass kg, sex ``male``/``female``,
    variants ``euler``, ``rigid-spine``, ``revolute-elbows``, ``ellipsoids``."""

def _model_from_toml(text: bytes) -> Model: ...
def _run_scenario(path: str, overrides: Optional[dict] = None) -> tuple[list[str], Matrix]: ...
def _inverse_dynamics(motion: str, grf: Optional[str] = None, loads: Optional[str] = None, model: Optional[str] = None,
                      height: Optional[float] = None, mass: Optional[float] = None, sex: str = "male",
                      filter: str = "butterworth", cutoff: float = 6.0, order: int = 2,
                      scale_to: Optional[str] = None, grf_cutoff: Optional[float] = None, compare: Optional[str] = None
                      ) -> tuple[list[tuple[str, tuple[list[str], Matrix]]], list[tuple[str, float]], list[str], dict]: ...
def _simulate(model: Model, q0: ArrayLike, v0: ArrayLike, duration: float = 1.0, rate: float = 100.0,
              formulation: str = "reduced", integrator: str = "bdf", rtol: float = 1e-6, atol: float = 1e-8,
              damping: bool = True, limits: bool = True) -> tuple[list[str], Matrix]: ...
