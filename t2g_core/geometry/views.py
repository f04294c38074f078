"""Scene transforms and views as pure numpy functions: SO(3) rotation of an object with its grasps,
single-view partial clouds, resampling to a fixed point count, stable resting poses on a table
and a depth camera's artefacts (uneven density, holes and missing patches, depth noise).

Units: metres. A grasp is the 66-d vector of ``t2g_core.domain.schema``. Its
``transl`` is the hand model's translation parameter: MANO (smplx) rotates
the hand about its root joint j0 (which depends on the betas), then adds
``transl``. Rotating the whole hand-object scene by R about the frame origin
therefore gives global orientation R @ R_g and ``transl' = R (transl + j0) - j0``.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull
from scipy.spatial.transform import Rotation

from t2g_core.domain.schema import SLICES

GLOBAL_ORIENT = slice(0, 3)


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """A uniformly random rotation matrix (3, 3)."""
    return Rotation.random(random_state=rng).as_matrix()


def random_rotations(n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` uniformly random rotation matrices (n, 3, 3)."""
    return Rotation.random(n, random_state=rng).as_matrix().reshape(n, 3, 3)


def rotate_grasps(grasps: np.ndarray, rotation: np.ndarray, root_joints: np.ndarray) -> np.ndarray:
    """Grasp vectors (G, 66) after rotating the scene about the origin.

    rotation: (3, 3), or (G, 3, 3) one per grasp. root_joints: (G, 3) or (3,)
    rest position of each hand's root joint for its betas (hand frame, zero
    pose, zero transl), metres. Returns a new array of the input's dtype.
    """
    src = np.asarray(grasps)
    g = src.astype(np.float64)
    r = np.broadcast_to(np.asarray(rotation, dtype=np.float64), (g.shape[0], 3, 3))
    j0 = np.broadcast_to(np.asarray(root_joints, dtype=np.float64), (g.shape[0], 3))
    orient = Rotation.from_matrix(r) * Rotation.from_rotvec(g[:, GLOBAL_ORIENT])
    g[:, GLOBAL_ORIENT] = orient.as_rotvec()
    t = SLICES["transl"]
    g[:, t] = np.einsum("gij,gj->gi", r, g[:, t] + j0) - j0
    return g.astype(src.dtype)


def translate_grasps(grasps: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """Grasp vectors (G, 66) after translating the scene by ``offset`` (3,) metres."""
    g = np.array(grasps, copy=True)
    g[:, SLICES["transl"]] += np.asarray(offset, dtype=g.dtype)
    return g


def hidden_point_removal(points: np.ndarray, viewpoint: np.ndarray, radius_exponent: float = 1.5) -> np.ndarray:
    """Indices of the points visible from ``viewpoint`` (Katz, Tal, Basri 2007, "Direct visibility of point sets").

    Spherical flipping about the viewpoint, then the convex hull: points on
    the hull are visible. points: (N, 3), viewpoint: (3,) m -> sorted (K,) int.
    The flipping radius is max distance * 10**radius_exponent: larger keeps more points near
    silhouettes, and beyond ~2.5 the hull loses precision and keeps hidden points too.
    """
    p = np.asarray(points, dtype=np.float64) - np.asarray(viewpoint, dtype=np.float64)
    norm = np.linalg.norm(p, axis=1, keepdims=True).clip(1e-12)
    radius = norm.max() * 10.0**radius_exponent
    flipped = p + 2.0 * (radius - norm) * p / norm
    hull = ConvexHull(np.vstack([flipped, np.zeros((1, 3))]))
    visible = hull.vertices[hull.vertices < len(p)]
    return np.sort(visible)


def random_viewpoint(
    points: np.ndarray, rng: np.random.Generator, distance: tuple[float, float] = (0.4, 1.0),
    elevation: tuple[float, float] | None = None,
) -> np.ndarray:
    """A camera position (3,) m in a uniformly random direction from the cloud's centroid,
    at a random distance in ``distance`` (metres; a tabletop depth camera's range).

    elevation: (low, high) degrees above the x-y plane to draw the direction from
    (uniform on the sphere's band, e.g. (15, 75) for a camera looking down on a
    table at z = const); None: any direction.
    """
    if elevation is None:
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
    else:
        sin_lo, sin_hi = np.sin(np.radians(elevation))
        z, az = rng.uniform(sin_lo, sin_hi), rng.uniform(0.0, 2 * np.pi)
        d = np.array([np.sqrt(1 - z * z) * np.cos(az), np.sqrt(1 - z * z) * np.sin(az), z])
    return np.asarray(points).mean(0) + d * rng.uniform(*distance)


def resample_indices(count: int, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` indices into ``count`` items: without replacement when possible, else every item
    once plus random repeats, in random order. -> (n,) int."""
    if count < 1:
        raise ValueError("cannot resample from an empty set")
    if count >= n:
        return rng.choice(count, size=n, replace=False)
    idx = np.concatenate([np.arange(count), rng.integers(0, count, size=n - count)])
    return rng.permutation(idx)


def stable_rest_rotations(
    points: np.ndarray, centre_of_mass: np.ndarray | None = None, min_prob: float = 0.01
) -> tuple[np.ndarray, np.ndarray]:
    """The stable resting poses of a rigid body on a horizontal table, with their quasi-static probabilities.

    points: (N, 3) m, the body's surface points or vertices (their convex hull is
    what touches the table). centre_of_mass: (3,) m; None: the points' mean.
    Each hull face catches the directions it subtends from the centre of mass
    (its solid angle); a face whose centre-of-mass projection falls outside it
    topples over the edge it falls beyond, until a stable face is reached (as
    ``trimesh.poses.compute_stable_poses``, vectorised). Coplanar faces count as
    one pose; poses below ``min_prob`` are dropped and the rest renormalised.
    Returns rotations (K, 3, 3) that turn the body to lie on its face with the
    face's outward normal pointing to -z, and probabilities (K,), most likely first.
    """
    pts = np.asarray(points, dtype=np.float64)
    hull = ConvexHull(pts)
    com = pts.mean(0) if centre_of_mass is None else np.asarray(centre_of_mass, dtype=np.float64)
    tri = hull.points[hull.simplices]  # (F, 3, 3)
    normal, offset = hull.equations[:, :3], hull.equations[:, 3]
    q = com - (normal @ com + offset)[:, None] * normal  # centre of mass projected on each face's plane
    # Barycentric coordinates of q in each face: the most negative names the edge (opposite vertex) it falls over.
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    area2 = np.einsum("ij,ij->i", np.cross(b - a, c - a), normal)
    bary = np.stack([np.einsum("ij,ij->i", np.cross(v1 - q, v2 - q), normal)
                     for v1, v2 in ((b, c), (c, a), (a, b))], axis=1) / area2[:, None]
    stable = bary.min(1) >= -1e-9
    nxt = np.where(stable, np.arange(len(tri)), hull.neighbors[np.arange(len(tri)), bary.argmin(1)])
    for _ in range(32):  # pointer jumping: 2**32 topples is more than any hull needs
        nxt = nxt[nxt]
    ends_stable = stable[nxt]
    A, B, C = a - com, b - com, c - com
    la, lb, lc = (np.linalg.norm(v, axis=1) for v in (A, B, C))
    num = np.abs(np.einsum("ij,ij->i", A, np.cross(B, C)))
    den = la * lb * lc + np.einsum("ij,ij->i", A, B) * lc + np.einsum("ij,ij->i", A, C) * lb \
        + np.einsum("ij,ij->i", B, C) * la
    solid = 2.0 * np.arctan2(num, den)  # solid angle of each face seen from the centre of mass
    mass = np.bincount(nxt[ends_stable], weights=solid[ends_stable], minlength=len(tri))
    faces = np.flatnonzero(mass > 0)
    # Coplanar stable faces are one pose: merge by their (rounded) plane.
    keys = np.round(np.concatenate([normal[faces], offset[faces, None]], axis=1), 6)
    _, first, group = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    prob = np.bincount(group.ravel(), weights=mass[faces]) / mass.sum()
    keep = np.flatnonzero(prob >= min_prob)
    keep = keep[np.argsort(-prob[keep], kind="stable")]
    n = normal[faces[first[keep]]]
    # The rotation taking each face's normal n to -z: about n x (-z) by the angle between them (about x when n = +z).
    axis = np.stack([-n[:, 1], n[:, 0], np.zeros(len(n))], axis=1)
    sin = np.linalg.norm(axis, axis=1)
    axis = np.where(sin[:, None] > 1e-12, axis / sin.clip(1e-12)[:, None], [1.0, 0.0, 0.0])
    rots = Rotation.from_rotvec(axis * np.arctan2(sin, -n[:, 2])[:, None]).as_matrix().reshape(-1, 3, 3)
    return rots, prob[keep] / prob[keep].sum()


def random_rest_rotation(rotations: np.ndarray, probs: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """One resting pose (3, 3) from ``stable_rest_rotations``, drawn by probability and turned by a
    uniformly random angle about the table's normal (+z)."""
    k = rng.choice(len(probs), p=probs)
    return Rotation.from_euler("z", rng.uniform(0.0, 2 * np.pi)).as_matrix() @ rotations[k]


def table_contact(points: np.ndarray, clearance: float = 0.002) -> np.ndarray:
    """Mask (N,) of the points within ``clearance`` (m) of the lowest z: hidden by the table they rest on."""
    z = np.asarray(points)[:, 2]
    return z < z.min() + clearance


def uneven_density_mask(
    points: np.ndarray, viewpoint: np.ndarray, rng: np.random.Generator, strength: float,
    normals: np.ndarray | None = None, wavelength: tuple[float, float] = (0.02, 0.08),
) -> np.ndarray:
    """Keep mask (N,) that thins a cloud unevenly, as a depth camera samples a surface.

    Each point is kept with probability ``1 - strength * (1 - w)``: w is a smooth
    random field in [0, 1] over space (a sum of 8 plane waves with wavelengths in
    ``wavelength`` metres), times the cosine of the incidence angle from
    ``viewpoint`` when ``normals`` (N, 3) are given (grazing surfaces return
    fewer samples). strength: 0 (keep all) to 1.
    """
    p = np.asarray(points, dtype=np.float64)
    k = rng.normal(size=(8, 3))
    k *= (2 * np.pi / rng.uniform(*wavelength, size=8) / np.linalg.norm(k, axis=1))[:, None]
    field = np.cos(p @ k.T + rng.uniform(0.0, 2 * np.pi, size=8)).sum(1) / np.sqrt(4.0)  # ~ unit variance
    w = 1.0 / (1.0 + np.exp(-2.0 * field))
    if normals is not None:
        ray = p - np.asarray(viewpoint, dtype=np.float64)
        ray /= np.linalg.norm(ray, axis=1, keepdims=True).clip(1e-12)
        w = w * np.abs(np.einsum("ij,ij->i", ray, np.asarray(normals, dtype=np.float64)))
    return rng.random(len(p)) >= strength * (1.0 - w)


def hole_mask(points: np.ndarray, rng: np.random.Generator, count: int, radius: tuple[float, float]) -> np.ndarray:
    """Keep mask (N,) with ``count`` round holes cut: all points within a radius drawn from ``radius``
    (metres) of a random point of the cloud are dropped (dark, shiny or out-of-range spots)."""
    p = np.asarray(points, dtype=np.float64)
    keep = np.ones(len(p), dtype=bool)
    if count <= 0 or len(p) == 0:
        return keep
    centres = p[rng.integers(0, len(p), size=count)]
    r = rng.uniform(*radius, size=count)
    d2 = ((p[:, None, :] - centres[None]) ** 2).sum(-1)  # (N, count)
    return ~(d2 < r**2).any(1)


def depth_noise(
    points: np.ndarray, viewpoint: np.ndarray, rng: np.random.Generator, sigma: float, reference: float = 0.5
) -> np.ndarray:
    """Offsets (N, 3) m along each point's viewing ray: Gaussian depth error of std ``sigma`` (m) at
    ``reference`` m from the camera, growing with the square of the range (structured-light and
    stereo depth cameras)."""
    ray = np.asarray(points, dtype=np.float64) - np.asarray(viewpoint, dtype=np.float64)
    rng_m = np.linalg.norm(ray, axis=1, keepdims=True).clip(1e-12)
    return ray / rng_m * rng.normal(size=(len(ray), 1)) * sigma * (rng_m / reference) ** 2
