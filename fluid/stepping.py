"""How a run ends on its end time without a sliver of a step."""
import math


def toward(dt, remaining):
    """The step to take with ``remaining`` time left when the step rule allows ``dt``: the
    remaining time in equal steps no longer than dt, remaining / ceil(remaining / dt) (dt
    itself when no end is set). A run then never ends on a sliver, and a DEM-only run keeps
    one step throughout: over a sliver, and over a step that changes, a resting block's
    contact force (the change of its velocity over the step) moved by up to 3 % of its
    weight."""
    if not math.isfinite(remaining):
        return dt
    return remaining / max(1, math.ceil(remaining / dt - 1e-9))
