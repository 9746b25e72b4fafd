"""Type stubs of the native module (python/src/lib.rs)."""

from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

Grid = Union[Tuple[int, int], str]
Pose = Tuple[float, float, float]
Sigma = Union[Mapping[str, float], Sequence[float], npt.ArrayLike]

__version__: str
SOURCES: List[str]
"""The 48 error sources in the contract's order (33 position-only, then 15 orientation)."""
KINDS: List[str]
"""The nine allocation kinds in the contract's order."""

class Error(ValueError):
    """Bad input: the command line's one-line message."""

class Design:
    """A design (docs/cli.md "Design file"), validated."""

    @staticmethod
    def default() -> "Design":
        """The embedded default design."""
    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> "Design":
        """A design file (TOML); raises Error as ``--design FILE`` does."""
    @staticmethod
    def loads(text: str) -> "Design":
        """A design from a design file's text."""
    def replace(self, values: Mapping[str, float]) -> "Design":
        """A validated copy with the named dimensions changed."""
    def keys(self) -> List[str]:
        """The dimensions' names (``chain12.active_length``, …)."""
    def __getitem__(self, name: str) -> float: ...
    @property
    def name(self) -> str: ...
    def dumps(self) -> str:
        """The design file's TOML text."""
    def save(self, path: Union[str, PathLike[str]]) -> None:
        """Writes the design file atomically."""

class Review:
    """A review file (docs/cli.md "Review file")."""

    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> "Review": ...
    @property
    def name(self) -> str: ...
    @property
    def design(self) -> Design: ...
    @property
    def sigma(self) -> Optional[npt.NDArray[np.float64]]:
        """The tolerance set (nine σ in KINDS order), or None."""
    @property
    def configurations(self) -> List[Dict[str, Any]]:
        """``[{"name", "angles_deg"}]``, the motor angles φ in degrees."""

def ik(design: Design, pose: Pose) -> Dict[str, Any]:
    """``ik --json`` of a pose (x, y, z) mm, with ``angles_deg`` (φ1..φ3) as an array."""

def ik_many(
    design: Design, poses: npt.ArrayLike
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_]]:
    """Poses (N, 3) mm -> (motor angles (N, 3) degrees, NaN where unreachable; reachable (N,))."""

def errmap(design: Design, pose: Pose) -> Dict[str, Any]:
    """``errmap --json`` with ``j_theta`` (3, 15) and ``j_r`` (3, 48) as arrays."""

def sensitivity(design: Design, grid: Optional[Grid] = None) -> Dict[str, Any]:
    """``sensitivity --json`` (default grid 71x41)."""

def allocate(
    design: Design,
    method: str = "optimum",
    grid: Optional[Grid] = None,
    seed: int = 0,
    population: Optional[int] = None,
    generations: Optional[int] = None,
    cp: Optional[float] = None,
) -> Dict[str, Any]:
    """``allocate --json``: method "optimum", "ga" or "both"."""

def montecarlo(
    design: Design,
    sigma: Optional[Sigma] = None,
    samples: int = 2000,
    seed: int = 0,
    grid: Optional[Grid] = None,
    distribution: str = "normal",
) -> Dict[str, Any]:
    """``montecarlo --json`` of a tolerance set (default: the certified optimum)."""

def calibrate(
    design: Design,
    measurements: Union[str, PathLike[str], npt.ArrayLike],
    robust: bool = True,
    prior: str = "none",
    register: bool = False,
) -> Dict[str, Any]:
    """``calibrate --measurements FILE --json``; an (N, 6) array or a measurements file."""

def check_design(
    design: Design, grid: Optional[Grid] = None, clearance_mm: float = 0.0
) -> Dict[str, Any]:
    """``{"nodes", "reachable", "beta_violations", "collisions", "feasible"}`` on a grid."""
