"""One grasp request, handled the same way by the grasp node and ``t2g bag run``.

A PointCloud2, a prompt and the :class:`RequestOptions` -> checked points
(metres, the cloud's frame) -> the pipeline -> a :class:`GraspReply`: the
``grasps/result`` JSON, the messages of the other outputs and the status.
Every reply, good or bad, carries the cloud's header (an empty frame_id
becomes ``default_frame_id``). :data:`OUTPUTS` lists what a request
publishes, in publishing order. Pure: no node, no ``rclpy.init``; callers
publish the messages or write them to a bag.
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Callable, Iterator, Mapping, Protocol

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import Header, String

from msg_adapters.grasp_markers import grasp_markers_cdr
from msg_adapters.grasp_msgs import diagnostic_array, error_result, grasp_result, joint_state, pose_array, result_json
from msg_adapters.gripper_msgs import gripper_markers_cdr, gripper_pose_array
from msg_adapters.marker_cdr import delete_all_cdr
from msg_adapters.point_cloud2 import xyz_from_cloud
from t2g_core.errors import InputError
from t2g_core.geometry.sampling import subsample_points
from t2g_core.grasp_set import GraspSet
from t2g_core.gripper import GripperConfig

__all__ = ["OUTPUTS", "RESULT", "STATUS", "GraspReply", "Output", "RequestOptions", "cloud_points", "failure",
           "no_cloud_error", "output_header", "serve"]


@dataclass(frozen=True)
class RequestOptions:
    """What a request's settings mean; the grasp node's parameters of the same names.

    ``preset`` names the pipeline's settings preset (``fast`` or ``paper``,
    ``t2g_core.pipeline.presets``); ``diffusion_steps`` and
    ``candidates_per_grasp`` 0 and ``opt_iterations`` -1 keep the preset's, other
    values override it. ``seed`` -1 draws a new random seed per request.
    ``max_points``: larger clouds are refused; clouds larger than the pipeline
    takes are subsampled.
    A prompt runs on a cloud received at most ``max_cloud_age_s`` before it,
    else on the first within ``cloud_wait_timeout_s`` after it.
    ``gripper_*``: the robot's parallel-jaw gripper (``t2g_core.gripper.GripperConfig``'s
    fields of those names, metres; a Franka Hand by default): its widest opening, finger
    length, palm distance behind the grasp centre, and the segmenter confidence under which
    a closing point does not count as on the named part.
    ``hold_check``: simulate each candidate holding the object against gravity along ``gravity``,
    a direction in the cloud's frame (``Text2Grasp.synthesize``'s ``hold_check`` and ``gravity``;
    the default -z suits a frame whose z points up, e.g. the robot's base), and rank the grasps
    that hold first.
    ``top_up``: a second round of candidates when too few of the first touch the named part
    (``Text2Grasp.synthesize``'s ``top_up``).
    ``dorsal_weight``: the optimiser's term keeping the back of the hand off the object (0: off;
    ``Text2Grasp.synthesize``'s ``dorsal_weight``).
    """

    num_grasps: int = 20
    preset: str = "fast"
    diffusion_steps: int = 0
    opt_iterations: int = -1
    candidates_per_grasp: int = 0
    hold_check: bool = False
    gravity: tuple[float, float, float] = (0.0, 0.0, -1.0)
    top_up: bool = True
    dorsal_weight: float = 0.0
    seed: int = -1
    max_points: int = 2_000_000
    max_cloud_age_s: float = 1.0
    cloud_wait_timeout_s: float = 5.0
    default_frame_id: str = "camera_link"
    joint_name_prefix: str = "rh_"
    marker_color_by: str = "rank"
    gripper_max_width: float = GripperConfig.max_width
    gripper_finger_depth: float = GripperConfig.finger_depth
    gripper_palm_offset: float = GripperConfig.palm_offset
    gripper_min_part_confidence: float = GripperConfig.min_part_confidence

    @classmethod
    def from_values(cls, values: Mapping[str, Any]) -> "RequestOptions":
        """The options named in ``values`` (e.g. all of a node's parameters; other names are ignored)."""
        return cls(**{f.name: values[f.name] for f in fields(cls) if f.name in values})

    @property
    def pipeline_seed(self) -> int | None:
        return None if self.seed < 0 else self.seed

    @property
    def gripper(self) -> GripperConfig:
        """The gripper these options describe (InputError, saying why, for an impossible one)."""
        return GripperConfig(max_width=self.gripper_max_width, finger_depth=self.gripper_finger_depth,
                             palm_offset=self.gripper_palm_offset,
                             min_part_confidence=self.gripper_min_part_confidence)

    def validated(self) -> "RequestOptions":
        """These options, once the settings that depend on each other are known to fit together
        (InputError saying why otherwise: e.g. a gripper palm behind its fingertips)."""
        _ = self.gripper
        return self

    @property
    def pipeline_settings(self) -> dict[str, Any]:
        """``synthesize`` keywords: the preset, the settings that override it and the gripper."""
        out: dict[str, Any] = {"preset": self.preset, "gripper": self.gripper}
        if self.diffusion_steps > 0:
            out["diffusion_steps"] = self.diffusion_steps
        if self.opt_iterations >= 0:
            out["opt_iterations"] = self.opt_iterations
        if self.candidates_per_grasp > 0:
            out["candidates_per_grasp"] = self.candidates_per_grasp
        if self.hold_check:
            out["hold_check"] = True
            out["gravity"] = self.gravity
        if not self.top_up:
            out["top_up"] = False
        if self.dorsal_weight > 0:
            out["dorsal_weight"] = self.dorsal_weight
        return out


@dataclass(frozen=True)
class Output:
    """A published output: topic (relative), message type, latched or a reliable stream, how it is
    made from a good request's grasps (None: made for every request, good or bad) and what it says
    when there are none (a failed request, zero grasps), so that no latched output keeps an
    earlier request's grasps."""

    topic: str
    msgtype: str
    latched: bool
    build: Callable[[GraspSet, Header, RequestOptions], Any] | None = None  # None from it: nothing to say
    empty: Callable[[Header], Any] | None = None


def _joints(grasps: GraspSet, header: Header, options: RequestOptions) -> Any:
    return joint_state(grasps, header, prefix=options.joint_name_prefix) if len(grasps) else None


RESULT, STATUS = "grasps/result", "grasps/status"
#: In publishing order: the result first (what clients wait for), the status last.
OUTPUTS: tuple[Output, ...] = (
    Output(RESULT, "std_msgs/msg/String", True),
    Output("grasps/joint_states", "sensor_msgs/msg/JointState", True, _joints,
           lambda h: JointState(header=h)),
    Output("grasps/poses", "geometry_msgs/msg/PoseArray", True, lambda g, h, o: pose_array(g, h),
           lambda h: PoseArray(header=h)),
    # CDR bytes: publishers and bags take them as they are (see grasp_markers).
    Output("grasps/markers", "visualization_msgs/msg/MarkerArray", True,
           lambda g, h, o: grasp_markers_cdr(g, h, color_by=o.marker_color_by), lambda h: delete_all_cdr(h, "grasps")),
    Output("grasps/gripper_poses", "geometry_msgs/msg/PoseArray", True, lambda g, h, o: gripper_pose_array(g, h),
           lambda h: PoseArray(header=h)),
    Output("grasps/gripper_markers", "visualization_msgs/msg/MarkerArray", True,
           lambda g, h, o: gripper_markers_cdr(g, h, o.gripper), lambda h: delete_all_cdr(h, "gripper")),
    Output(STATUS, "diagnostic_msgs/msg/DiagnosticArray", False),
)


class Synthesizer(Protocol):
    """``Text2Grasp`` or ``Text2GraspProcess``."""

    config: Any

    def synthesize(self, points: np.ndarray, prompt: str, num_grasps: int = 20, seed: int | None = None,
                   **kwargs: Any) -> GraspSet: ...


@dataclass(frozen=True)
class GraspReply:
    """What one request publishes: the result, the grasp outputs of a good request (made from
    ``grasps`` with ``options`` as they are published, so the result goes out before the heavy
    marker arrays are written) and the status."""

    request_id: str
    header: Header
    result: dict[str, Any]
    level: str  # of the status: "OK", "WARN" or "ERROR"
    summary: str  # the status message
    grasps: GraspSet | None = None  # None: a request without grasps (failed, or superseded)
    options: RequestOptions | None = None
    # without grasps: publish the grasp outputs' empty messages (a failed request), or nothing
    # on them (a superseded one, which never ran: the last answer's grasps stay up)
    clears: bool = True

    @property
    def ok(self) -> bool:
        return bool(self.result["ok"])

    def status(self, latency_s: float, name: str, **extra: Any) -> DiagnosticArray:
        """The status: request_id, latency_s (the caller's measure), num_grasps, error, then ``extra``."""
        return diagnostic_array(self.header, self.level, self.summary, {
            "request_id": self.request_id, "latency_s": latency_s, "num_grasps": len(self.result["grasps"]),
            "error": self.result["error"], **extra}, name=name)

    def outputs(self, latency_s: float, name: str, **extra: Any) -> Iterator[tuple[str, Any]]:
        """(topic, message or CDR bytes) pairs in the order of :data:`OUTPUTS`, each made when it is
        asked for; the status as :meth:`status` makes it. A grasp output with nothing to say (no
        joint states for zero grasps; every one of a failed request) is its ``empty`` message (with
        the request's header), so none keeps an earlier answer; a failed reply that does not
        ``clears`` leaves them out."""
        yield RESULT, String(data=result_json(self.result))
        for o in OUTPUTS:
            if o.build is None:
                continue
            msg = None if self.grasps is None else o.build(self.grasps, self.header, self.options)
            if msg is not None:
                yield o.topic, msg
            elif self.grasps is not None or self.clears:
                yield o.topic, o.empty(self.header)
        yield STATUS, self.status(latency_s, name, **extra)


def cloud_points(cloud: PointCloud2, max_points: int) -> np.ndarray:
    """(N, 3) finite coordinates in metres in the cloud's frame, or InputError saying what is wrong."""
    n = int(cloud.width) * int(cloud.height)
    if n == 0:
        raise InputError("the point cloud on object_cloud is empty (width * height = 0)")
    if n > max_points:
        raise InputError(
            f"the point cloud has {n:,} points, more than max_points = {max_points:,}; "
            f"downsample it first (e.g. a voxel grid filter) or raise max_points"
        )
    points = xyz_from_cloud(cloud, skip_nans=True)
    if len(points) == 0:
        raise InputError(f"all {n:,} points of the cloud are NaN or infinite; check the sensor and its filters")
    return points


def output_header(header: Header, default_frame_id: str) -> Header:
    """``header``; an empty frame_id becomes ``default_frame_id`` (outputs never carry an empty one)."""
    return header if header.frame_id.strip() else Header(stamp=header.stamp, frame_id=default_frame_id)


def no_cloud_error(topic: str, options: RequestOptions, latest_age_s: float | None, hint: str = "") -> str:
    """The error of a prompt that found no cloud in time on ``topic`` (its resolved name;
    ``latest_age_s``: None when none came yet; ``hint``: a likely cause, e.g. a QoS mismatch)."""
    age = "" if latest_age_s is None else f" (the latest is {latest_age_s:.1f} s old)"
    return (f"no point cloud received on {topic} within {options.max_cloud_age_s:g} s before "
            f"or {options.cloud_wait_timeout_s:g} s after the prompt{age}" + (f": {hint}" if hint else ""))


def failure(request_id: str, prompt: str, header: Header, error: str, level: str = "ERROR",
            clears: bool = True) -> GraspReply:
    """The ``ok: false`` reply: the result with ``error``, empty grasp outputs (none with ``clears``
    False) and a status of ``level``."""
    result = error_result(request_id=request_id, prompt=prompt, frame_id=header.frame_id, stamp=header.stamp,
                          error=error)
    return GraspReply(request_id, header, result, level, error, clears=clears)


def serve(pipeline: Synthesizer, cloud: PointCloud2, prompt: str, request_id: str,
          options: RequestOptions) -> GraspReply:
    """Run one request; bad input (cloud or prompt) gives an ``ok: false`` reply saying what to change.

    Errors of the pipeline other than ``InputError`` propagate.
    """
    header = output_header(cloud.header, options.default_frame_id)
    seed = options.pipeline_seed
    try:
        points = cloud_points(cloud, options.max_points)
        limit = pipeline.config.max_input_points
        if len(points) > limit:  # max_points may allow more than the pipeline takes
            points = points[subsample_points(points, limit, seed=seed)]
        grasps = pipeline.synthesize(points, prompt, num_grasps=options.num_grasps, seed=seed,
                                     **options.pipeline_settings)
    except InputError as exc:
        return failure(request_id, prompt, header, str(exc))
    result = grasp_result(grasps, request_id=request_id, frame_id=header.frame_id, stamp=header.stamp)
    summary = f"{len(grasps)} grasps for {grasps.part or '?'} of {grasps.category or '?'}"
    return GraspReply(request_id, header, result, "OK", summary, grasps, options)
