"""Initial particle layouts: water boxes and fixed walls (boxes, tanks, polylines).

Convention: a solid's face is the geometric line given in the scene; its first layer
of wall particles sits dx/2 inside the solid and the fluid's first layer dx/2 outside,
so fluid and wall particles start one spacing apart. ``layers`` rows of wall particles
give the fluid a full kernel (3 rows for h/dx ≤ 1.5 with a 2h support).
"""
import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree


def lattice(x0, x1, z0, z1, dx):
    """Centres of the dx × dx cells that tile [x0, x1] × [z0, z1] (cells cut by the edge dropped)."""
    nx = int(math.floor((x1 - x0) / dx + 1e-9))
    nz = int(math.floor((z1 - z0) / dx + 1e-9))
    xs = x0 + dx * (np.arange(nx) + 0.5)
    zs = z0 + dx * (np.arange(nz) + 0.5)
    gx, gz = np.meshgrid(xs, zs, indexing="ij")
    return gx.ravel(), gz.ravel()


@dataclass
class WaterBox:
    """A rectangle of water at rest, its free surface at z1."""

    x0: float
    x1: float
    z0: float
    z1: float

    def particles(self, dx):
        return lattice(self.x0, self.x1, self.z0, self.z1, dx)

    def surface(self, dx):
        """The free surface of the water laid at spacing dx: the top of its top row of cells,
        below z1 by the part of a cell that did not fit (0.5 m deep at dx = 0.04 m holds 12
        rows, 0.48 m of water). The water's pressure is hydrostatic below it: measured from
        z1, the top rows would start with dx/2 of head too much and spring up."""
        return self.z0 + dx * math.floor((self.z1 - self.z0) / dx + 1e-9)


@dataclass
class BoxWall:
    """A solid rectangle; wall particles fill a shell ``layers`` deep inside its faces."""

    x0: float
    x1: float
    z0: float
    z1: float

    def particles(self, dx, layers):
        x, z = lattice(self.x0, self.x1, self.z0, self.z1, dx)
        depth = np.minimum.reduce([x - self.x0, self.x1 - x, z - self.z0, self.z1 - z])
        keep = depth < layers * dx
        return x[keep], z[keep]

    def contains(self, x, z):
        return (x > self.x0) & (x < self.x1) & (z > self.z0) & (z < self.z1)

    def bounds(self):
        return self.x0, self.x1, self.z0, self.z1


@dataclass
class TankWall:
    """An open-topped tank whose inner faces are x = x0, x = x1 and z = z0, walls up to z1."""

    x0: float
    x1: float
    z0: float
    z1: float

    def boxes(self, dx, layers):
        t = layers * dx
        return [BoxWall(self.x0 - t, self.x1 + t, self.z0 - t, self.z0),
                BoxWall(self.x0 - t, self.x0, self.z0, self.z1),
                BoxWall(self.x1, self.x1 + t, self.z0, self.z1)]

    def particles(self, dx, layers):
        parts = [b.particles(dx, layers) for b in self.boxes(dx, layers)]
        return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])

    def contains(self, x, z):
        return (x < self.x0) | (x > self.x1) | (z < self.z0)

    def bounds(self):
        return self.x0, self.x1, self.z0, self.z1


@dataclass
class PolylineWall:
    """A solid bounded by a polyline; ``side`` ('left' or 'right' of the direction of travel)
    is where the solid lies. Particles run along each segment at spacing ≈ dx, in
    ``layers`` rows offset (l + ½) dx into the solid; the wedge left open at a convex
    corner of the solid is filled with arcs."""

    points: np.ndarray
    side: str

    def __post_init__(self):
        self.points = np.asarray(self.points, dtype=np.float64)

    def _normals(self):
        t = np.diff(self.points, axis=0)
        t /= np.linalg.norm(t, axis=1)[:, None]
        sign = 1.0 if self.side == "right" else -1.0
        return t, sign * np.column_stack([t[:, 1], -t[:, 0]])

    def particles(self, dx, layers):
        t, nrm = self._normals()
        xs, zs = [], []
        for a, b, n in zip(self.points[:-1], self.points[1:], nrm):
            count = max(1, int(round(np.linalg.norm(b - a) / dx)))
            s = (np.arange(count) + 0.5) / count
            base = a + s[:, None] * (b - a)
            for layer in range(layers):
                row = base + (layer + 0.5) * dx * n
                xs.append(row[:, 0])
                zs.append(row[:, 1])
        for k in range(1, len(self.points) - 1):
            a0 = math.atan2(nrm[k - 1][1], nrm[k - 1][0])
            turn = math.remainder(math.atan2(nrm[k][1], nrm[k][0]) - a0, 2 * math.pi)
            cross = t[k - 1][0] * t[k][1] - t[k - 1][1] * t[k][0]
            if (cross > 0) == (self.side == "right") and abs(turn) > 1e-9:
                for layer in range(layers):
                    rad = (layer + 0.5) * dx
                    count = int(math.ceil(rad * abs(turn) / dx))
                    ang = a0 + turn * np.arange(1, count) / count
                    xs.append(self.points[k][0] + rad * np.cos(ang))
                    zs.append(self.points[k][1] + rad * np.sin(ang))
        return np.concatenate(xs), np.concatenate(zs)

    def contains(self, x, z):
        """Inside the solid: on the solid side of the nearest segment (signed distance < 0)."""
        pts = np.column_stack([np.asarray(x, float), np.asarray(z, float)])
        t, nrm = self._normals()
        best = np.full(len(pts), np.inf)
        inside = np.zeros(len(pts), bool)
        for a, b, tt, n in zip(self.points[:-1], self.points[1:], t, nrm):
            ab = b - a
            s = np.clip(((pts - a) @ ab) / (ab @ ab), 0.0, 1.0)
            d = pts - (a + s[:, None] * ab)
            dist = np.linalg.norm(d, axis=1)
            closer = dist < best - 1e-12
            best = np.where(closer, dist, best)
            inside = np.where(closer, d @ n > 0.0, inside)
        return inside

    def bounds(self):
        return (self.points[:, 0].min(), self.points[:, 0].max(),
                self.points[:, 1].min(), self.points[:, 1].max())


def remove_duplicates(x, z, tol):
    """Drop the later of any two points closer than ``tol`` (overlapping walls, corners)."""
    pairs = cKDTree(np.column_stack([x, z])).query_pairs(tol, output_type="ndarray")
    keep = np.ones(len(x), bool)
    for i, j in pairs[np.argsort(pairs[:, 1])] if len(pairs) else []:
        if keep[i]:
            keep[j] = False
    return keep


def clear_of_walls(fx, fz, wx, wz, walls, dx):
    """Mask of water particles that lie outside every solid and at least 0.75 dx from
    every wall particle."""
    keep = np.ones(len(fx), bool)
    for wall in walls:
        keep &= ~wall.contains(fx, fz)
    if len(wx):
        dist, _ = cKDTree(np.column_stack([wx, wz])).query(np.column_stack([fx, fz]))
        keep &= dist >= 0.75 * dx
    return keep


def inside_polygon(x, z, polygon):
    """Even-odd test of points (x, z) against a closed polygon [(x, z), ...]."""
    x, z = np.asarray(x, float), np.asarray(z, float)
    poly = np.asarray(polygon, float)
    inside = np.zeros(x.shape, bool)
    for (xa, za), (xb, zb) in zip(poly, np.roll(poly, -1, axis=0)):
        crosses = (za > z) != (zb > z)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = xa + (z - za) * (xb - xa) / (zb - za)
        inside ^= crosses & (x < xc)
    return inside


def polygon_shell(polygon, dx, layers, origin=(0.0, 0.0)):
    """Boundary particles of a solid body: the points of the lattice origin + (i + ½) dx
    inside ``polygon`` that lie within ``layers`` dx of its outline. With the water's
    lattice as ``origin`` the body's particles continue it, and a box whose faces lie on
    the lattice's cell faces has its outer particles dx/2 inside them (the convention of
    the fixed walls). A body lattice out of step with the water's starts the water around
    it ringing and gives the wrong buoyancy at first (docs/validation/coupling.md)."""
    poly = np.asarray(polygon, float)
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    first = np.floor((lo - np.asarray(origin)) / dx)
    n = np.ceil((hi - lo) / dx).astype(int) + 2
    gx, gz = np.meshgrid(origin[0] + dx * (first[0] + np.arange(n[0]) + 0.5),
                         origin[1] + dx * (first[1] + np.arange(n[1]) + 0.5), indexing="ij")
    x, z = gx.ravel(), gz.ravel()
    keep = inside_polygon(x, z, poly)
    x, z = x[keep], z[keep]
    keep = _edge_distance(np.column_stack([x, z]), poly) < layers * dx
    return x[keep], z[keep]


def _edge_distance(points, poly):
    """Distance from each point to the polygon's outline."""
    best = np.full(len(points), np.inf)
    for a, b in zip(poly, np.roll(poly, -1, axis=0)):
        ab = b - a
        s = np.clip(((points - a) @ ab) / (ab @ ab), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(points - (a + s[:, None] * ab), axis=1))
    return best
