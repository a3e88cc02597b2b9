"""The protocol every moving boundary follows (the piston, fluid/wavemaker.py; the DEM
blocks, coupling/coupler.py): what the solver asks of it, and nothing else. The fluid
never imports the coupler; a block only has to fit these shapes."""
from typing import Protocol, runtime_checkable

import numpy as np

from .particles import Particles


@runtime_checkable
class BoundaryDriver(Protocol):
    """Moves boundary particles: sets x, z, u, w of ``particles`` at ``index`` for time t
    (called at the half step and at the end of every step). A driver may also have
    ``observe(solver, t, dt)``, called after the rates at the half step (the coupler reads
    the fluid's forces there and steps the DEM), and ``state()``/``load_state(state)`` for
    checkpoints."""

    def move(self, particles: Particles, index: np.ndarray, t: float) -> None: ...


@runtime_checkable
class MovingBoundary(Protocol):
    """A solid whose boundary particles move: ``kind`` (PISTON or BODY), its particles'
    start positions and positions in its own frame, ``particles(dx, layers) -> (x, z, xr,
    zr)``, and ``contains(x, z)`` (inside its solid: water there is dropped at the start).
    It is its own ``BoundaryDriver``, or names one as ``batch`` that moves several together."""

    kind: int

    def particles(self, dx: float, layers: int) -> tuple: ...

    def contains(self, x: np.ndarray, z: np.ndarray) -> np.ndarray: ...


def driver_of(boundary: MovingBoundary) -> BoundaryDriver:
    """The driver that moves ``boundary``'s particles: its ``batch``, or itself."""
    driver = getattr(boundary, "batch", boundary)
    if not isinstance(driver, BoundaryDriver):
        raise TypeError(f"{type(boundary).__name__} has no move(particles, index, t) and names no batch that has")
    return driver
