"""fullcircle: accuracy design of a 3-DOF parallel manipulator with full-circle rotation.

The same core as the ``fullcircle`` command line (docs/python.md): every function returns
the numbers its ``--json`` prints for the same inputs, arrays as numpy arrays; bad input
raises :class:`Error` (a ``ValueError``) with the command line's one-line message. Long
calls release the GIL and stop on Ctrl+C.

>>> import fullcircle as fc
>>> d = fc.Design.default()
>>> round(fc.allocate(d, grid=(36, 21))["cost"], 3)
54.703
"""

from ._native import (
    Design,
    Error,
    KINDS,
    Review,
    SOURCES,
    __version__,
    allocate,
    calibrate,
    check_design,
    errmap,
    ik,
    ik_many,
    montecarlo,
    sensitivity,
)

__all__ = [
    "Design",
    "Error",
    "KINDS",
    "Review",
    "SOURCES",
    "__version__",
    "allocate",
    "calibrate",
    "check_design",
    "errmap",
    "ik",
    "ik_many",
    "montecarlo",
    "sensitivity",
]
