"""On-disk layout of a dataset built by ``t2g data build`` (and read by training/eval).

A dataset folder holds:
- ``manifest.json``: preset, seed, counts, quality statistics, versions, and
  ``hash`` (sha256 over the split files), recorded in checkpoints.
- ``{split}.npz`` for split in ``train``, ``val``, ``test``, ``unseen``, with
  the arrays of ``SPLIT_ARRAYS`` below (object arrays prefixed ``obj_``, grasp
  arrays prefixed ``g_``).
- ``meshes/{obj_id}.npz``: watertight object mesh (``vertices``, ``faces``,
  ``face_labels``, ``part_names``, ``category``) in the same object-centred frame.

Frames and units: every object is expressed in its canonical frame, centred at
the centroid of its surface samples (``obj_points`` average to zero), metres.
A grasp's 66-d vector is ``pose (48) | betas (10) | transl (3) | fingers (5)``
where ``transl`` is the hand model's translation parameter in that frame (the
hand-object offset) and ``fingers`` marks the fingers touching the object
(thumb, index, middle, ring, little) as 0/1.
"""
from __future__ import annotations

SPLITS = ("train", "val", "test", "unseen")
NUM_SURFACE_POINTS = 4096  # stored per object; models subsample to 2,048
GRASP_DIM = 66
SLICES = {"pose": slice(0, 48), "betas": slice(48, 58), "transl": slice(58, 61), "fingers": slice(61, 66)}

# name -> (shape with O objects, P points, K max parts, G grasps; dtype)
SPLIT_ARRAYS = {
    "obj_ids": ("(O,)", "str"),
    "obj_category": ("(O,)", "str"),
    "obj_part_names": ("(O, K)", "str, '' padded"),
    "obj_points": ("(O, P, 3)", "float32"),
    "obj_normals": ("(O, P, 3)", "float32"),
    "obj_labels": ("(O, P)", "int8, index into the object's part names"),
    "g_obj": ("(G,)", "int32, index into the objects"),
    "g_vec": ("(G, 66)", "float32, the grasp vector"),
    "g_part": ("(G,)", "int8, part index named by the contact labeller"),
    "g_intended_part": ("(G,)", "int8, part the synthesiser aimed at"),
    "g_type": ("(G,)", "str, grasp type (power, pinch, tripod, lateral, hook, ...)"),
    "g_hand": ("(G,)", "str, hand model name"),
}
