"""``t2g-grasp-node``: grasps for the latest object cloud whenever a prompt arrives.

Topics (relative, so namespaces and remapping work; see INTERFACES.md):
in ``object_cloud`` (sensor_msgs/PointCloud2, sensor-data QoS unless
``cloud_qos:=reliable``) and ``grasp_prompt`` (std_msgs/String, reliable);
out ``grasps/result`` (String JSON), ``grasps/joint_states`` (best grasp),
``grasps/poses``, ``grasps/markers`` (the last result, reliable and
transient local) and ``grasps/status`` (DiagnosticArray). Every output
carries the cloud's header (frame_id and stamp); a cloud without a frame_id
gets ``default_frame_id``, with a warning.

A prompt runs on the newest cloud if that cloud was received at most
``max_cloud_age_s`` before the prompt (receipt times on this node's steady
clock, so unsynchronised sensor clocks and bag stamps do not matter); else
it waits up to ``cloud_wait_timeout_s`` for the next cloud, else it fails.
Inference runs in a child process (``t2g_core.pipeline.process``), driven by
one worker thread fed by a latest-wins queue of
``queue_size`` requests: when it is full a new prompt pushes out the oldest
pending one, which gets an ``ok: false`` result. Every request, good or bad,
gets exactly one result with its ``request_id`` (``<node name>-<n>``) and one
status. A 20 Hz timer measures how late the executor runs callbacks;
the status reports the worst delay since the previous status as
``max_callback_delay_ms``.
"""
from __future__ import annotations

import threading
import time
import traceback
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import Header, String
from visualization_msgs.msg import MarkerArray

from msg_adapters.grasp_markers import COLOR_BY, grasp_markers_cdr
from msg_adapters.grasp_msgs import diagnostic_array, error_result, grasp_result, joint_state, pose_array, result_json
from msg_adapters.point_cloud2 import xyz_from_cloud
from t2g_core.errors import InputError
from t2g_core.geometry.sampling import subsample_points
from t2g_core.grasp_set import GraspSet
from t2g_core.pipeline.memory import release_free_memory
from t2g_core.pipeline.process import InferenceProcessError, ProcessSpec, Text2GraspProcess
from t2g_ros import params
from t2g_ros.node_runner import parse_cli, run_nodes
from t2g_ros.params import ParamSpec
from t2g_ros.request_queue import LatestSlot, LatestWinsQueue

NODE_NAME = "t2g_grasp_node"
SUPERSEDED = "superseded by a newer prompt"
DELAY_TIMER_PERIOD_S = 0.05
#: Last result for late joiners (RViz, a robot that subscribes after the fact).
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
CLOUD_QOS = {"sensor_data": qos_profile_sensor_data, "reliable": QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)}


def _frame_id(value: Any) -> str | None:
    return None if value.strip() else "default_frame_id must not be empty"


PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("hand", "openhand", "hand model: the shipped open hand, or MANO from your own file",
              choices=("openhand", "mano"), read_only=True),
    ParamSpec("mano_path", "", "MANO_RIGHT.pkl or its folder, for hand 'mano' "
              "(empty: $T2G_MANO_PATH or $MANO_MODEL_DIR)", read_only=True),
    ParamSpec("checkpoint_dir", "", "folder of trained checkpoints (empty: the shipped ones)", read_only=True),
    ParamSpec("device", "cpu", "torch device for inference", choices=("cpu", "cuda"), read_only=True),
    ParamSpec("num_grasps", 20, "grasps per request, ranked best first", bounds=(1, 256)),
    ParamSpec("diffusion_steps", 100, "denoising steps (fewer: faster, coarser)", bounds=(1, 100)),
    ParamSpec("opt_iterations", 200, "contact optimisation iterations (0: none)", bounds=(0, 1000)),
    ParamSpec("candidates_per_grasp", 2, "grasps optimised per grasp published; the best are kept "
              "(1: fastest)", bounds=(1, 8)),
    ParamSpec("seed", -1, "random seed of each request (-1: a new random one each time)", bounds=(-1, 2**31 - 1)),
    ParamSpec("cloud_qos", "sensor_data", "QoS of the object_cloud subscription (best effort or reliable)",
              choices=tuple(CLOUD_QOS), read_only=True),
    ParamSpec("max_cloud_age_s", 1.0, "a prompt uses the latest cloud if received at most this long "
              "before the prompt, by this node's clock", bounds=(0.0, 3600.0)),
    ParamSpec("cloud_wait_timeout_s", 5.0, "else it waits this long for the next cloud", bounds=(0.0, 600.0)),
    ParamSpec("default_frame_id", "camera_link", "frame_id for clouds that have none", check=_frame_id),
    ParamSpec("joint_name_prefix", "rh_", "prefix of the names on grasps/joint_states"),
    ParamSpec("marker_color_by", "rank", "colour of the hand markers, best green to worst red",
              choices=COLOR_BY),
    ParamSpec("max_points", 2_000_000, "clouds with more points are refused; big ones are subsampled",
              bounds=(100, 50_000_000)),
    ParamSpec("queue_size", 1, "prompts pending while one runs; a newer prompt pushes out the oldest",
              bounds=(1, 10)),
)


@dataclass(frozen=True)
class GraspRequest:
    request_id: str
    prompt: str
    received: float  # time.monotonic() s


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


class GraspNode(Node):
    """The grasp node; the model is loaded once, in the constructor."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        params.declare(self, PARAMS)
        p = params.values(self, PARAMS)
        # In a child process: inference in this one would hold the GIL and delay every callback.
        self.pipeline = Text2GraspProcess(ProcessSpec(
            hand=p["hand"], mano_path=p["mano_path"] or None, device=p["device"],
            checkpoint_dir=p["checkpoint_dir"] or None,
        ))
        self._inference_pid = self.pipeline.pid
        self.get_logger().info(f"model loaded in {self.pipeline.load_seconds:.1f} s by inference process "
                               f"{self._inference_pid} (hand {p['hand']}, {p['device']})")

        self._count = 0
        self._closing = threading.Event()
        self._delay_lock = threading.Lock()
        self._max_delay_s = 0.0
        self._last_tick: float | None = None  # the first tick only starts the clock
        self.requests: LatestWinsQueue[GraspRequest] = LatestWinsQueue(p["queue_size"])
        self.clouds: LatestSlot[PointCloud2] = LatestSlot()

        self.pub_result = self.create_publisher(String, "grasps/result", LATCHED)
        self.pub_joints = self.create_publisher(JointState, "grasps/joint_states", LATCHED)
        self.pub_poses = self.create_publisher(PoseArray, "grasps/poses", LATCHED)
        self.pub_markers = self.create_publisher(MarkerArray, "grasps/markers", LATCHED)
        self.pub_status = self.create_publisher(DiagnosticArray, "grasps/status", RELIABLE)
        self.create_subscription(PointCloud2, "object_cloud", self.clouds.put, CLOUD_QOS[p["cloud_qos"]])
        self.create_subscription(String, "grasp_prompt", self._on_prompt, RELIABLE)
        self.create_timer(DELAY_TIMER_PERIOD_S, self._on_tick)
        self.add_post_set_parameters_callback(self._on_params_set)

        self._worker = threading.Thread(target=self._work, name="t2g-grasp-worker", daemon=True)
        self._worker.start()
        self.get_logger().info("ready: waiting for clouds on object_cloud and prompts on grasp_prompt")

    # --- executor callbacks: quick, never wait for inference -----------------------------
    def _on_prompt(self, msg: String) -> None:
        self._count += 1
        req = GraspRequest(f"{self.get_name()}-{self._count}", msg.data, time.monotonic())
        self.get_logger().info(f"{req.request_id}: prompt {req.prompt[:80]!r}")
        for old in self.requests.put(req):
            self._fail(old, SUPERSEDED, self._fallback_header(), level="WARN")

    def _on_tick(self) -> None:
        now = time.monotonic()
        if self._last_tick is None:
            self._last_tick = now
            return
        late = now - self._last_tick - DELAY_TIMER_PERIOD_S
        self._last_tick = now
        with self._delay_lock:
            self._max_delay_s = max(self._max_delay_s, late)

    def _on_params_set(self, changed: list[Parameter]) -> None:
        for p in changed:
            if p.name == "queue_size":
                for old in self.requests.resize(p.value):
                    self._fail(old, SUPERSEDED, self._fallback_header(), level="WARN")

    # --- worker thread --------------------------------------------------------------------
    def _work(self) -> None:
        while (req := self.requests.get()) is not None:
            try:
                self._serve(req)
                release_free_memory()  # the request's clouds and messages
            except Exception:  # a bug must not stop the worker; the request still gets an answer
                if self._closing.is_set() or not self.context.ok():
                    return  # publishing failed because the node is shutting down
                self.get_logger().error(f"{req.request_id}: internal error\n{traceback.format_exc()}")
                self._fail(req, "internal error in the grasp node; see its log", self._fallback_header())

    def _serve(self, req: GraspRequest) -> None:
        p = params.values(self, PARAMS)
        cloud = self.clouds.wait_newer(req.received - p["max_cloud_age_s"], req.received + p["cloud_wait_timeout_s"])
        if self._closing.is_set():
            return
        if cloud is None:
            _, received = self.clouds.latest()
            age = "" if received == float("-inf") else f" (the latest is {time.monotonic() - received:.1f} s old)"
            self._fail(req, f"no point cloud received on object_cloud within {p['max_cloud_age_s']:g} s before "
                       f"or {p['cloud_wait_timeout_s']:g} s after the prompt{age}", self._fallback_header())
            return
        header = self._header(cloud)
        seed = None if p["seed"] < 0 else p["seed"]
        try:
            points = cloud_points(cloud, p["max_points"])
            limit = self.pipeline.config.max_input_points
            if len(points) > limit:  # max_points may allow more than the pipeline takes
                points = points[subsample_points(points, limit, seed=seed)]
            try:
                grasps = self.pipeline.synthesize(
                    points, req.prompt, num_grasps=p["num_grasps"], seed=seed,
                    diffusion_steps=p["diffusion_steps"], opt_iterations=p["opt_iterations"],
                    candidates_per_grasp=p["candidates_per_grasp"],
                )
            finally:
                self._log_restart()
        except InputError as exc:
            self._fail(req, str(exc), header)
            return
        except InferenceProcessError as exc:
            if self._closing.is_set():
                return
            self.get_logger().error(f"{req.request_id}: {exc}")
            self._fail(req, "the inference process failed on this request; it restarts for the next one "
                       "(see the node's log)", header)
            return
        self._publish(req, grasps, header, p)

    def _publish(self, req: GraspRequest, grasps: GraspSet, header: Header, p: dict[str, Any]) -> None:
        result = grasp_result(grasps, request_id=req.request_id, frame_id=header.frame_id, stamp=header.stamp)
        self.pub_result.publish(String(data=result_json(result)))  # first: what clients wait for
        latency = time.monotonic() - req.received
        if len(grasps):
            self.pub_joints.publish(joint_state(grasps, header, prefix=p["joint_name_prefix"]))
        self.pub_poses.publish(pose_array(grasps, header))
        self._status(header, "OK", f"{len(grasps)} grasps for {grasps.part or '?'} of {grasps.category or '?'}",
                     req.request_id, latency, len(grasps), None)
        self.pub_markers.publish(grasp_markers_cdr(grasps, header, color_by=p["marker_color_by"]))
        self.get_logger().info(f"{req.request_id}: {len(grasps)} grasps in {latency:.2f} s")

    # --- helpers --------------------------------------------------------------------------
    def _log_restart(self) -> None:
        """Log when the inference process was started again (the previous one died)."""
        pid = self.pipeline.pid
        if pid is not None and pid != self._inference_pid:
            self._inference_pid = pid
            self.get_logger().warning(f"model reloaded in {self.pipeline.load_seconds:.1f} s by inference "
                                      f"process {pid}: the previous one died")

    def _fail(self, req: GraspRequest, error: str, header: Header, level: str = "ERROR") -> None:
        """Publish the ok: false result and status of a request, and log it."""
        result = error_result(request_id=req.request_id, prompt=req.prompt, frame_id=header.frame_id,
                              stamp=header.stamp, error=error)
        self.pub_result.publish(String(data=result_json(result)))
        self._status(header, level, error, req.request_id, time.monotonic() - req.received, 0, error)
        # One call site per severity: rclpy refuses a severity change at the same call site.
        if level == "WARN":
            self.get_logger().warning(f"{req.request_id}: {error}")
        else:
            self.get_logger().error(f"{req.request_id}: {error}")

    def _status(self, header: Header, level: str, message: str, request_id: str, latency: float,
                num_grasps: int, error: str | None) -> None:
        with self._delay_lock:
            delay, self._max_delay_s = self._max_delay_s, 0.0
        self.pub_status.publish(diagnostic_array(header, level, message, {
            "request_id": request_id, "latency_s": latency, "num_grasps": num_grasps, "error": error,
            "max_callback_delay_ms": max(delay, 0.0) * 1e3,
        }, name=self.get_name()))

    def _header(self, cloud: PointCloud2) -> Header:
        """The cloud's header; an empty frame_id becomes default_frame_id (never published empty)."""
        if cloud.header.frame_id.strip():
            return cloud.header
        default = self.get_parameter("default_frame_id").value
        self.get_logger().warning(f"the cloud has no frame_id; using default_frame_id {default!r}",
                                  throttle_duration_sec=10.0)
        return Header(stamp=cloud.header.stamp, frame_id=default)

    def _fallback_header(self) -> Header:
        """For answers without a cloud of their own: the latest cloud's header, else now in default_frame_id."""
        cloud, _ = self.clouds.latest()
        if cloud is not None:
            return self._header(cloud)
        return Header(stamp=self.get_clock().now().to_msg(), frame_id=self.get_parameter("default_frame_id").value)

    def destroy_node(self) -> None:
        """Stop the worker and the inference process (a request in hand is dropped), then destroy the node."""
        self._closing.set()
        self.requests.close()
        self.clouds.close()
        self.pipeline.close()
        if self._worker.is_alive():
            self._worker.join(timeout=30.0)
        super().destroy_node()


def main(args: Sequence[str] | None = None) -> int:
    argv = parse_cli("t2g-grasp-node", "Text2Grasp grasp node: part-aware hand grasps for point clouds.",
                     params.help_text(NODE_NAME, PARAMS), args)
    return run_nodes([GraspNode], argv)


if __name__ == "__main__":
    raise SystemExit(main())
