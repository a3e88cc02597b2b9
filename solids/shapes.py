"""Block templates for the multi-sphere DEM (paper §2, Fig. 2-3).

A block is a rigid set of spheres laid along its outline (the paper spaces them
0.002 m over the surface). Coordinates are the body frame in the x-z plane, with
the origin on the centroid of the outline.

2D convention: a block is a prism one metre deep along y, so every mass is per
metre of width: m = rho A (kg/m) and I = rho J (kg m), where A (m^2) and the polar
second moment J = int (x^2 + z^2) dA (m^4, about the centroid) are integrated
over the geometric outline, never taken from the spheres or from pybullet.
"""

from dataclasses import dataclass

import numpy as np

PAPER_SPACING = 0.002
"""Surface-sphere spacing of the paper's cross blocks (m)."""


def rotate(points, theta):
    """Body-frame (x, z) points (n, 2) turned counter-clockwise by theta."""
    c, s = np.cos(theta), np.sin(theta)
    return np.asarray(points) @ np.array([[c, s], [-s, c]])


@dataclass(frozen=True)
class Shape:
    """A multi-sphere block template.

    centres (n, 2) and radii (n,) are the spheres, outline (m, 2) the polygon
    (counter-clockwise) that the area and inertia come from, all in the body
    frame (centroid at the origin). ``centroid`` is where the centroid lay in the
    caller's input coordinates (zero for the symmetric templates).
    """

    kind: str
    centres: np.ndarray
    radii: np.ndarray
    outline: np.ndarray
    area: float
    polar_moment: float
    centroid: np.ndarray

    def mass(self, density):
        """Mass per metre of width, m = rho A (kg/m)."""
        return density * self.area

    def inertia(self, density):
        """Moment of inertia about the centroid per metre of width, I = rho J (kg m)."""
        return density * self.polar_moment

    @property
    def reach(self):
        """Largest distance from the centroid to a sphere surface (m)."""
        return float(np.max(np.hypot(*self.centres.T) + self.radii))


def polygon_properties(vertices):
    """Area A, centroid c and polar second moment J about c of a simple polygon.

    Shoelace sums over edges (x_i, z_i) -> (x_{i+1}, z_{i+1}) with
    a_i = x_i z_{i+1} - x_{i+1} z_i:  A = sum a_i / 2,
    c = sum (p_i + p_{i+1}) a_i / (6 A),
    J_origin = sum (x_i^2 + x_i x_{i+1} + x_{i+1}^2 + z_i^2 + z_i z_{i+1} + z_{i+1}^2) a_i / 12,
    J = J_origin - A |c|^2.  Vertices must run counter-clockwise (A > 0).
    """
    v = np.asarray(vertices, dtype=float)
    x, z = v[:, 0], v[:, 1]
    xn, zn = np.roll(x, -1), np.roll(z, -1)
    a = x * zn - xn * z
    area = a.sum() / 2.0
    if area <= 0.0:
        raise ValueError(f"outline must be a counter-clockwise polygon with positive area, got area {area:g}")
    c = np.array([((x + xn) * a).sum(), ((z + zn) * a).sum()]) / (6.0 * area)
    j0 = ((x * x + x * xn + xn * xn + z * z + z * zn + zn * zn) * a).sum() / 12.0
    return area, c, j0 - area * (c @ c)


def _inset(outline, r):
    """Miter offset of a counter-clockwise polygon inward by r: each vertex moves by
    r (n1 + n2) / (1 + n1 . n2), n1, n2 the inward unit normals of its two edges."""
    edge = np.roll(outline, -1, axis=0) - outline
    edge /= np.linalg.norm(edge, axis=1)[:, None]
    inward = np.column_stack([-edge[:, 1], edge[:, 0]])
    n1, n2 = np.roll(inward, 1, axis=0), inward
    return outline + r * (n1 + n2) / (1.0 + np.sum(n1 * n2, axis=1))[:, None]


def _spheres_along(outline, spacing, radius):
    """Sphere centres on the outline inset by the radius, at most ``spacing`` apart,
    one on every corner; centres closer than 1e-9 m to another are merged."""
    path = _inset(outline, radius)
    points = []
    for a, b in zip(path, np.roll(path, -1, axis=0)):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / spacing - 1e-9)))
        points.append(a + np.outer(np.arange(n) / n, b - a))
    points = np.concatenate(points)
    keep = []
    for p in points:
        if all(np.linalg.norm(p - q) > 1e-9 for q in keep):
            keep.append(p)
    return np.array(keep)


def _check_positive(**values):
    for name, value in values.items():
        if not np.isfinite(value) or value <= 0.0:
            raise ValueError(f"{name} must be positive, got {value!r}")


def _from_outline(kind, outline, spacing, radius):
    """Template with spheres of ``radius`` (default spacing / 2) along ``outline``."""
    radius = spacing / 2.0 if radius is None else radius
    _check_positive(spacing=spacing, radius=radius)
    area, c, j = polygon_properties(outline)
    outline = np.asarray(outline, dtype=float) - c
    centres = _spheres_along(outline, spacing, radius)
    return Shape(kind, centres, np.full(len(centres), float(radius)), outline, area, j, c)


def cross(length, width, spacing=PAPER_SPACING, radius=None):
    """The paper's cross block: two bars ``length`` x ``width`` crossing at their
    middles at right angles (a plus sign). A = 2 L b - b^2,
    J = L b (L^2 + b^2) / 6 - b^4 / 6."""
    _check_positive(length=length, width=width)
    if width >= length:
        raise ValueError(f"cross: width {width!r} must be smaller than length {length!r}")
    radius = spacing / 2.0 if radius is None else radius
    if radius > width / 2.0:
        raise ValueError(f"cross: sphere radius {radius!r} exceeds half the bar width {width / 2.0!r}")
    a, h = length / 2.0, width / 2.0
    outline = [(a, -h), (a, h), (h, h), (h, a), (-h, a), (-h, h),
               (-a, h), (-a, -h), (-h, -h), (-h, -a), (h, -a), (h, -h)]
    return _from_outline("cross", outline, spacing, radius)


def box(width, height, spacing=PAPER_SPACING, radius=None):
    """Rectangle ``width`` (x) by ``height`` (z). A = w h, J = w h (w^2 + h^2) / 12."""
    _check_positive(width=width, height=height)
    radius = spacing / 2.0 if radius is None else radius
    if radius > min(width, height) / 2.0:
        raise ValueError(f"box: sphere radius {radius!r} exceeds half the smaller side")
    w, h = width / 2.0, height / 2.0
    return _from_outline("box", [(-w, -h), (w, -h), (w, h), (-w, h)], spacing, radius)


def disk(radius, spacing=PAPER_SPACING, sphere_radius=None):
    """Circular disk. A = pi R^2, J = pi R^4 / 2 (exact circle, not the polygon).
    A disk smaller than two surface spheres is one sphere of its own radius."""
    _check_positive(radius=radius)
    r = spacing / 2.0 if sphere_radius is None else sphere_radius
    _check_positive(spacing=spacing, sphere_radius=r)
    if r >= radius:
        raise ValueError(f"disk: sphere radius {r!r} must be smaller than the disk radius {radius!r}")
    n = max(3, int(np.ceil(2.0 * np.pi * (radius - r) / spacing)))
    phi = 2.0 * np.pi * np.arange(n) / n
    centres = (radius - r) * np.column_stack([np.cos(phi), np.sin(phi)])
    m = 64
    psi = 2.0 * np.pi * np.arange(m) / m
    outline = radius * np.column_stack([np.cos(psi), np.sin(psi)])
    return Shape("disk", centres, np.full(n, float(r)), outline,
                 np.pi * radius**2, np.pi * radius**4 / 2.0, np.zeros(2))


def sphere(radius):
    """A single sphere (a disk in 2D) of ``radius``: A = pi R^2, J = pi R^4 / 2."""
    _check_positive(radius=radius)
    m = 64
    psi = 2.0 * np.pi * np.arange(m) / m
    outline = radius * np.column_stack([np.cos(psi), np.sin(psi)])
    return Shape("sphere", np.zeros((1, 2)), np.array([float(radius)]), outline,
                 np.pi * radius**2, np.pi * radius**4 / 2.0, np.zeros(2))


def custom(centres, radii, outline):
    """Spheres at ``centres`` (n, 2) with ``radii`` (n,: one per centre, or one number for
    all), and the counter-clockwise polygon ``outline`` that gives area, centroid and
    inertia; everything is shifted so that the centroid of the outline is the body origin."""
    centres = np.atleast_2d(np.asarray(centres, dtype=float))
    if centres.shape[1] != 2 or len(centres) == 0:
        raise ValueError(f"custom: centres must be an (n, 2) array, got shape {centres.shape}")
    radii = np.asarray(radii, dtype=float)
    if radii.ndim == 1 and len(radii) != len(centres):
        raise ValueError(f"custom: {len(centres)} sphere centres but {len(radii)} radii: give one radius per centre")
    radii = np.broadcast_to(radii, (len(centres),)).copy()
    if np.any(~np.isfinite(radii)) or np.any(radii <= 0.0):
        raise ValueError("custom: every radius must be positive")
    area, c, j = polygon_properties(outline)
    return Shape("custom", centres - c, radii, np.asarray(outline, dtype=float) - c, area, j, c)


TEMPLATES = {"cross": cross, "box": box, "disk": disk, "sphere": sphere, "custom": custom}


def make(kind, **params):
    """Template by name, e.g. ``make("cross", length=0.05, width=0.017)``."""
    if kind not in TEMPLATES:
        raise ValueError(f"unknown shape {kind!r} (known: {', '.join(TEMPLATES)})")
    try:
        return TEMPLATES[kind](**params)
    except TypeError as err:
        raise ValueError(f"shape {kind!r}: {err}") from None
