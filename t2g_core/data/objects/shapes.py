"""Solid building blocks for the procedural objects: manifold3d solids in metres.

Every function returns a closed, oriented ``manifold3d.Manifold``. Round parts
are revolved about +z; flat parts are extruded outlines; bars and loops are
2-D sections swept along planar paths. Booleans between them happen in the
category generators; ``assembly.PartAssembler`` then labels the result.
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np
from manifold3d import CrossSection, Manifold
from scipy.interpolate import CubicSpline, PchipInterpolator

SEGMENTS = 48  # facets around round parts: smooth enough to grasp, cheap to query


def pchip(knots: np.ndarray, n: int) -> np.ndarray:
    """(n, 2) points of a smooth, overshoot-free curve through ``knots`` (K, 2), sampled
    uniformly in the first coordinate (which must increase strictly)."""
    knots = np.asarray(knots, dtype=np.float64)
    t = np.linspace(knots[0, 0], knots[-1, 0], n)
    return np.stack([t, PchipInterpolator(knots[:, 0], knots[:, 1])(t)], axis=1)


def revolve(profile_zr: np.ndarray, segments: int = SEGMENTS) -> Manifold:
    """Solid of revolution about +z bounded by the radius profile ``r(z)``.

    profile_zr: (N, 2) rows ``(z, r)``, z strictly increasing, r >= 0 (metres);
    the solid spans z[0]..z[-1] and is closed by the axis.
    """
    z, r = profile_zr[:, 0], np.maximum(profile_zr[:, 1], 0.0)
    # Counter-clockwise in the (r, z) half-plane: out along the bottom, up the side, back along the top.
    poly = np.concatenate([[[0.0, z[0]]], np.stack([r, z], axis=1), [[0.0, z[-1]]]])
    return Manifold.revolve(CrossSection([poly]), segments)


def hollow_revolve(profile_zr: np.ndarray, wall: float, bottom: float,
                   segments: int = SEGMENTS) -> tuple[Manifold, Manifold]:
    """Outer solid and cavity of an open-topped vessel of revolution about +z.

    profile_zr: (N, 2) outer ``(z, r)`` profile, z increasing, from the base to the rim.
    wall: side-wall thickness (m), normal to the wall; bottom: base thickness (m), >= wall.
    Returns ``(outer, cavity)``; the vessel is ``outer - cavity``. Subtracting the
    cavity last also trims anything attached (a handle root) out of the inside.
    """
    z, r = profile_zr[:, 0], profile_zr[:, 1]
    right = np.stack([r, z], axis=1)
    top = np.array([[r[-1], z[-1] + 1.0], [-r[-1], z[-1] + 1.0]])  # extend through the rim to open the top
    silhouette = CrossSection([np.concatenate([right, top, right[::-1] * [-1.0, 1.0]])])
    inner = silhouette.offset(-wall) ^ CrossSection.square((1.0, 2.0)).translate((0.0, z[0] + bottom))
    return revolve(profile_zr, segments), Manifold.revolve(inner, segments)


def pan_profile(radius: float, depth: float, flare: float, corner: float, n_corner: int = 10) -> np.ndarray:
    """(N, 2) outer ``(z, r)`` of a flat-bottomed vessel: a rounded corner of radius ``corner`` tangent
    to a straight side leaning out by ``flare`` (radians from vertical), rim ``radius`` at z = ``depth`` (m)."""
    psi = np.linspace(0.0, np.pi / 2 - flare, n_corner)
    arc = np.stack([corner * (1 - np.cos(psi)), corner * np.sin(psi)], axis=1)  # (z, r - base radius)
    side_z = np.linspace(arc[-1, 0], depth, 6)[1:]
    side = np.stack([side_z, arc[-1, 1] + (side_z - arc[-1, 0]) * np.tan(flare)], axis=1)
    prof = np.concatenate([arc, side])
    prof[:, 1] += radius - prof[-1, 1]  # base radius chosen so the rim lands on ``radius``
    return prof


def flatten_y(solid: Manifold, factor: float, z_flat: float, z_round: float) -> Manifold:
    """Squash ``solid`` along y by ``factor`` below ``z_flat``, easing back to round at ``z_round``.

    Gives oval bottles whose neck stays round. Heights in metres, z_flat < z_round.
    """
    def warp(v: np.ndarray) -> np.ndarray:
        t = np.clip((v[:, 2] - z_flat) / (z_round - z_flat), 0.0, 1.0)
        out = v.copy()
        out[:, 1] *= factor + (1.0 - factor) * t * t * (3 - 2 * t)  # smoothstep blend
        return out

    return solid.warp_batch(warp)


def squarish(solid: Manifold, power: float, z_square: float, z_round: float) -> Manifold:
    """Make a solid of revolution about +z square-sectioned below ``z_square``, easing back to round
    at ``z_round`` (metres, z_square < z_round): radii scale to a superellipse of exponent ``power``
    (2 = circle, larger = squarer) whose sides stay where the circle touched x and y."""
    def warp(v: np.ndarray) -> np.ndarray:
        t = np.clip((v[:, 2] - z_square) / (z_round - z_square), 0.0, 1.0)
        n = power + (2.0 - power) * t * t * (3 - 2 * t)  # smoothstep blend of the exponent
        theta = np.arctan2(v[:, 1], v[:, 0])
        k = (np.abs(np.cos(theta)) ** n + np.abs(np.sin(theta)) ** n) ** (-1.0 / n)
        out = v.copy()
        out[:, :2] *= k[:, None]
        return out

    return solid.warp_batch(warp)


def radial_ribs(solid: Manifold, count: int, depth: float, z0: float, z1: float) -> Manifold:
    """Cut ``count`` rounded flutes of relative ``depth`` into a solid of revolution about +z.

    Only the band z0..z1 (metres) is fluted; the depth fades in over 15 % of the band at each end.
    """
    def warp(v: np.ndarray) -> np.ndarray:
        theta = np.arctan2(v[:, 1], v[:, 0])
        u = np.clip((v[:, 2] - z0) / (z1 - z0), 0.0, 1.0)
        fade = np.clip(np.minimum(u, 1.0 - u) / 0.15, 0.0, 1.0)
        k = 1.0 - depth * fade * (0.5 + 0.5 * np.cos(count * theta)) ** 2
        out = v.copy()
        out[:, :2] *= k[:, None]
        return out

    return solid.warp_batch(warp)


def rounded_rect(width: float, height: float, radius: float) -> CrossSection:
    """Centred ``width`` x ``height`` rectangle (m) with corners rounded to ``radius``."""
    radius = min(radius, 0.499 * min(width, height))
    core = CrossSection.square((width - 2 * radius, height - 2 * radius), center=True)
    return core.offset(radius, circular_segments=32)


def ellipse(a: float, b: float, segments: int = 32) -> CrossSection:
    """Centred ellipse with semi-axes ``a`` (first axis) and ``b`` (second axis), metres."""
    return CrossSection.circle(1.0, segments).scale((a, b))


def extrude_xz(outline_xz: np.ndarray | CrossSection, thickness: float) -> Manifold:
    """Flat plate: an outline in the x-z plane, ``thickness`` (m) along y, centred on y = 0.

    outline_xz: (N, 2) polygon ``(x, z)`` in either winding, or a CrossSection in (x, z).
    """
    cs = outline_xz if isinstance(outline_xz, CrossSection) else CrossSection([ccw(outline_xz)])
    # Extrusion runs along +z; rotating +90 degrees about x sends (a, b, c) -> (a, -c, b).
    return Manifold.extrude(cs, thickness).translate((0.0, 0.0, -thickness / 2)).rotate((90.0, 0.0, 0.0))


def sweep(section: CrossSection, path: np.ndarray, plane_normal=(0.0, 1.0, 0.0), *,
          scale: Callable[[np.ndarray], np.ndarray] | None = None, divisions: int = 64) -> Manifold:
    """Sweep a 2-D ``section`` along a planar polyline ``path`` (P, 3), metres.

    The section's first axis follows the in-plane normal ``plane_normal x tangent``
    and its second axis ``plane_normal``. ``scale(s)`` (s in 0..1 along the path)
    tapers the section. Bends must be gentler than half the section's size.
    """
    path = np.asarray(path, dtype=np.float64)
    n = np.asarray(plane_normal, dtype=np.float64)
    n = n / np.linalg.norm(n)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    tangent = np.gradient(path, arc, axis=0)
    side = np.cross(n, tangent)
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    length = arc[-1]

    def warp(v: np.ndarray) -> np.ndarray:
        s = np.clip(v[:, 2], 0.0, length)
        at = lambda a: np.stack([np.interp(s, arc, a[:, k]) for k in range(3)], axis=1)  # noqa: E731
        centre, u = at(path), at(side)
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        k = scale(s / length) if scale is not None else 1.0
        return centre + (k * v[:, 0])[:, None] * u + (k * v[:, 1])[:, None] * n

    # (section x, section y, arc length) -> frame (side, normal, tangent): right-handed, so orientation holds.
    return Manifold.extrude(section, length, n_divisions=divisions).warp_batch(warp)


def spline_path(knots: np.ndarray, n: int = 72) -> np.ndarray:
    """(n, 3) points of a smooth curve through ``knots`` (K, 3), metres.

    A cubic spline in chord length, sampled uniformly along that parameter.
    """
    knots = np.asarray(knots, dtype=np.float64)
    chord = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(knots, axis=0), axis=1))])
    return CubicSpline(chord, knots, axis=0)(np.linspace(0.0, chord[-1], n))


def rounded_polyline(corners_xz: np.ndarray, radius: float | np.ndarray, n_arc: int = 10) -> np.ndarray:
    """(P, 3) path in the x-z plane (y = 0) along the polyline ``corners_xz`` (K, 2), metres,
    each interior corner replaced by a circular arc of ``radius`` (one, or K - 2 values) tangent to both legs.

    Legs must be longer than the arcs' tangent lengths (``radius / tan(half the turn)``).
    """
    c = np.asarray(corners_xz, dtype=np.float64)
    radii = np.broadcast_to(np.asarray(radius, dtype=np.float64), (len(c) - 2,))
    points = [c[:1]]
    for a, b, d, radius in zip(c[:-2], c[1:-1], c[2:], radii):
        u, v = (a - b) / np.linalg.norm(a - b), (d - b) / np.linalg.norm(d - b)
        half = 0.5 * np.arccos(np.clip(u @ v, -1.0, 1.0))  # half the angle between the legs
        p, q = b + u * radius / np.tan(half), b + v * radius / np.tan(half)
        centre = b + (u + v) / np.linalg.norm(u + v) * radius / np.sin(half)
        a0, a1 = (np.arctan2(*(w - centre)[::-1]) for w in (p, q))
        a1 = a0 + (a1 - a0 + np.pi) % (2 * np.pi) - np.pi  # the short way round
        t = np.linspace(a0, a1, n_arc)
        points.append(centre + radius * np.stack([np.cos(t), np.sin(t)], axis=1))
    points.append(c[-1:])
    xz = np.concatenate(points)
    return np.stack([xz[:, 0], np.zeros(len(xz)), xz[:, 1]], axis=1)


def ring_xz(centre_xz: tuple[float, float], radius: float, section: CrossSection,
            segments: int = SEGMENTS) -> Manifold:
    """A closed ring (torus) lying in the x-z plane: ``section`` (in-plane, along y) swept
    round a circle of ``radius`` about ``centre_xz`` (metres)."""
    ring = Manifold.revolve(section.translate((radius, 0.0)), segments)  # about z, in the x-y plane
    return ring.rotate((90.0, 0.0, 0.0)).translate((centre_xz[0], 0.0, centre_xz[1]))


def arc_path(centre_xz: tuple[float, float], radius: float, start_deg: float, end_deg: float,
             n: int = 48) -> np.ndarray:
    """(n, 3) points of a circular arc in the x-z plane (y = 0); angles from +x towards +z."""
    t = np.radians(np.linspace(start_deg, end_deg, n))
    return np.stack([centre_xz[0] + radius * np.cos(t), np.zeros(n), centre_xz[1] + radius * np.sin(t)], axis=1)


def ccw(poly: np.ndarray) -> np.ndarray:
    """The polygon (N, 2) in counter-clockwise order (positive shoelace area)."""
    poly = np.asarray(poly, dtype=np.float64)
    x, y = poly[:, 0], poly[:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    return poly if area > 0 else poly[::-1]
