"""Readers for users who have the real datasets: AffordPose and OakInk (shape subset).

Each returns the project's types: objects as ``PartMesh`` (metres, a part
label per face when the dataset has parts) and hands as ``GraspRecord``
(MANO pose 48 / betas 10 / transl 3 when present). Nothing is downloaded;
pickles are read only through ``t2g_core.domain.safe_pickle``, which never runs code.
"""
from t2g_core.data.readers.affordpose import AffordPoseSample, find_affordpose_files, read_affordpose
from t2g_core.data.readers.grasp_record import GraspRecord, grasp_from_mapping
from t2g_core.data.readers.oakink import (find_oakink_grasps, read_oakbase_parts, read_oakink_grasp,
                                          read_oakink_object)
from t2g_core.domain.safe_pickle import load_pickle

__all__ = ["AffordPoseSample", "GraspRecord", "find_affordpose_files", "find_oakink_grasps", "grasp_from_mapping",
           "load_pickle", "read_affordpose", "read_oakbase_parts", "read_oakink_grasp", "read_oakink_object"]
