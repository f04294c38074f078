"""Grasp diversity: entropy and cluster size of K-means over hand joints."""
from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike
from scipy.cluster.vq import kmeans2
from scipy.stats import entropy as histogram_entropy

from t2g_core.errors import InputError
from t2g_core.hand.base import NUM_JOINTS

NUM_CLUSTERS = 20
OBJECT_CLUSTERS = 5  # per object: 20 grasps in 20 clusters would always give ln 20
NUM_RESTARTS = 10
# k-means seeds whose pooled entropies are averaged: one clustering of the same grasps moves the
# entropy by a few hundredths, as much as the differences between rows that matter.
ENTROPY_SEEDS = 10


def _kmeans(features: np.ndarray, k: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Best of NUM_RESTARTS k-means++ runs (lowest within-cluster squared distance): centroids, labels."""
    rng = np.random.default_rng(seed)
    best = None
    with warnings.catch_warnings():
        # An empty cluster only makes that restart worse; the best restart is kept.
        warnings.filterwarnings("ignore", message="One of the clusters is empty")
        for _ in range(NUM_RESTARTS):
            centroids, labels = kmeans2(features, k, minit="++", seed=rng)  # `seed`: scipy >= 1.11
            inertia = float(np.sum((features - centroids[labels]) ** 2))
            if best is None or inertia < best[0]:
                best = (inertia, centroids, labels)
    return best[1], best[2]


def diversity(joints: ArrayLike, *, num_clusters: int = NUM_CLUSTERS, seed: int = 0) -> tuple[float, float]:
    """(entropy, cluster_size_cm) of a set of grasps.

    joints: (G, 21, 3) m in the object's canonical frame (pool all test
    grasps). Features are the joints in cm flattened to 63 numbers, clustered
    by K-means (scipy ``kmeans2``, k-means++ init, best of 10 seeded restarts)
    into ``min(num_clusters, G, distinct samples)`` clusters. Entropy is the
    natural log entropy of the cluster-size histogram (at most ln 20 ~ 3.0);
    cluster size is the mean distance of a sample to its centroid, cm.
    """
    arr = np.asarray(joints, dtype=np.float64)
    if arr.ndim != 3 or arr.shape[1:] != (NUM_JOINTS, 3) or len(arr) == 0:
        raise InputError(f"joints must have shape (G, {NUM_JOINTS}, 3) in metres, G >= 1, got {arr.shape}")
    if not np.isfinite(arr).all():
        raise InputError("joints contain NaN or infinite values; drop or fix those grasps")
    features = arr.reshape(len(arr), -1) * 100.0
    k = min(int(num_clusters), len(np.unique(features, axis=0)))
    if k < 1:
        raise InputError(f"num_clusters must be >= 1, got {num_clusters}")
    if k == 1:
        centroids, labels = features.mean(axis=0, keepdims=True), np.zeros(len(features), dtype=np.int64)
    else:
        centroids, labels = _kmeans(features, k, seed)
    counts = np.bincount(labels, minlength=k)
    size = np.linalg.norm(features - centroids[labels], axis=1).mean()
    return float(histogram_entropy(counts)), float(size)


def entropy_over_seeds(joints: ArrayLike, *, seeds: int = ENTROPY_SEEDS,
                       num_clusters: int = NUM_CLUSTERS) -> tuple[float, float]:
    """(mean, std) of ``diversity``'s entropy over the k-means seeds 0 .. ``seeds`` - 1 for the
    same grasps (joints (G, 21, 3) m; std with ddof 0): the protocol's single figure is seed 0's,
    and the std says how far one clustering alone moves it."""
    if int(seeds) < 1:
        raise InputError(f"seeds must be >= 1, got {seeds}")
    values = [diversity(joints, num_clusters=num_clusters, seed=s)[0] for s in range(int(seeds))]
    return float(np.mean(values)), float(np.std(values))


def per_group_diversity(joints: ArrayLike, groups: ArrayLike, *, num_clusters: int = OBJECT_CLUSTERS,
                        seed: int = 0) -> tuple[float | None, float | None]:
    """(entropy, cluster_size_cm) of each group's grasps clustered alone, averaged over groups.

    joints: (G, 21, 3) m; groups: (G,) labels, e.g. the object of each grasp. A group
    of fewer than two grasps says nothing about spread and is skipped; (None, None)
    when no group has two. Entropy is at most ln ``num_clusters`` (ln 5 ~ 1.61).
    """
    arr = np.asarray(joints, dtype=np.float64)
    labels = np.asarray(groups)
    if len(labels) != len(arr):
        raise InputError(f"groups must label every grasp: {len(labels)} labels for {len(arr)} grasps")
    groups_of, index, counts = np.unique(labels, return_inverse=True, return_counts=True)
    found = [diversity(arr[index == i], num_clusters=num_clusters, seed=seed)
             for i in range(len(groups_of)) if counts[i] >= 2]
    if not found:
        return None, None
    return float(np.mean([e for e, _ in found])), float(np.mean([c for _, c in found]))
