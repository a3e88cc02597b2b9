"""The one error a run raises when it goes unstable, whichever part finds it (a fluid
particle out of bounds, a block out of the domain, the fluid-body force balance broken):
the time loop stops on it with exit 3 and keeps what it had written. Plain Python, so a
scene with no fluid imports it without numba."""


class Unstable(RuntimeError):
    """A run that must stop; ``diagnosis`` says at which step, time and where."""

    def __init__(self, diagnosis: str):
        super().__init__(diagnosis)
        self.diagnosis = diagnosis
