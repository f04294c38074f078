"""``t2g-grasp-node``: grasps for the latest object cloud whenever a prompt arrives.

Topics (relative, so namespaces and remapping work; see INTERFACES.md): in
``object_cloud`` (sensor_msgs/PointCloud2, sensor-data QoS unless
``cloud_qos:=reliable``) and ``grasp_prompt`` (std_msgs/String, reliable);
out the outputs of :data:`msg_adapters.grasp_request.OUTPUTS`. Parameters:
:data:`t2g_ros.params.GRASP_PARAMS`. A request is handled by
:func:`msg_adapters.grasp_request.serve`, as ``t2g bag run`` handles it.

A prompt runs on the newest cloud if that cloud was received at most
``max_cloud_age_s`` before the prompt (receipt times on this node's steady
clock, so unsynchronised sensor clocks and bag stamps do not matter); else
it waits up to ``cloud_wait_timeout_s`` for the next cloud, else it fails.
Inference runs in a child process (``t2g_core.pipeline.process``), driven by
one worker thread fed by a latest-wins queue of ``queue_size`` requests:
when it is full a new prompt pushes out the oldest pending one, which gets
an ``ok: false`` result. A publisher thread sends each reply's outputs, in
the order the replies were made, so the worker hands the next request to the
child while the previous one's markers are still being written (a client
that asks again as soon as it has a result does not wait for them). Every
request, good or bad, gets exactly one result with its ``request_id``
(``<node name>-<n>``) and one status, whose ``max_callback_delay_ms`` is the
worst executor delay since the previous status; a failed one clears the
latched grasp outputs (``GraspReply.outputs``), a superseded one leaves the
last answer's grasps up.
"""
from __future__ import annotations

import queue
import threading
import time
import traceback
from dataclasses import dataclass
from typing import Any

from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSCompatibility, qos_check_compatible
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header, String

from msg_adapters.cdr import message_class
from msg_adapters.grasp_request import (OUTPUTS, RESULT, GraspReply, RequestOptions, failure, no_cloud_error,
                                        output_header, serve)
from t2g_core.pipeline.memory import release_free_memory
from t2g_core.pipeline.process import InferenceProcessError, ProcessSpec, Text2GraspProcess
from t2g_ros import params, qos
from t2g_ros.callback_delay import CallbackDelay
from t2g_ros.node_runner import node_main
from t2g_ros.params import GRASP_NODE_NAME as NODE_NAME
from t2g_ros.params import GRASP_PARAMS as PARAMS
from t2g_ros.request_queue import LatestSlot, LatestWinsQueue, receipt_time
from t2g_ros.severity_log import log_at

SUPERSEDED = "superseded by a newer prompt"


@dataclass(frozen=True)
class GraspRequest:
    request_id: str
    prompt: str
    received: float  # time.monotonic() s


class GraspNode(Node):
    """The grasp node; the model is loaded once, in the constructor."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        params.declare(self, PARAMS, params.grasp_joint_check)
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
        self.delay = CallbackDelay().attach(self)
        self.requests: LatestWinsQueue[GraspRequest] = LatestWinsQueue(p["queue_size"])
        self.clouds: LatestSlot[PointCloud2] = LatestSlot()
        self.pubs = {o.topic: self.create_publisher(message_class(o.msgtype), o.topic, qos.output_qos(o.latched))
                     for o in OUTPUTS}
        self._cloud_sub = self.create_subscription(PointCloud2, "object_cloud", self._on_cloud,
                                                   qos.CLOUD[p["cloud_qos"]])
        prompts = self.create_subscription(String, "grasp_prompt", self._on_prompt, qos.RELIABLE)
        self.add_post_set_parameters_callback(self._on_params_set)
        self._outbox: queue.SimpleQueue[tuple[GraspRequest, GraspReply] | None] = queue.SimpleQueue()
        self._publisher = threading.Thread(target=self._send, name="t2g-grasp-publisher", daemon=True)
        self._publisher.start()
        self._worker = threading.Thread(target=self._work, name="t2g-grasp-worker", daemon=True)
        self._worker.start()
        self.get_logger().info(f"ready: waiting for clouds on {self._cloud_sub.topic_name} and prompts on "
                               f"{prompts.topic_name}")

    # --- executor callbacks: quick, never wait for inference -----------------------------
    def _on_cloud(self, msg: PointCloud2, info: dict) -> None:
        self.clouds.put(msg, receipt_time(info))

    def _on_prompt(self, msg: String, info: dict) -> None:
        self._count += 1
        req = GraspRequest(f"{self.get_name()}-{self._count}", msg.data, receipt_time(info))
        self._supersede(self.requests.put(req))

    def _on_params_set(self, changed: list[Parameter]) -> None:
        for p in changed:
            if p.name == "queue_size":
                self._supersede(self.requests.resize(p.value))

    def _supersede(self, dropped: list[GraspRequest]) -> None:
        for old in dropped:
            self._outbox.put((old, failure(old.request_id, old.prompt, self._fallback_header(), SUPERSEDED, "WARN",
                                           clears=False)))

    # --- worker thread --------------------------------------------------------------------
    def _work(self) -> None:
        while (req := self.requests.get()) is not None:
            self.get_logger().info(f"{req.request_id}: prompt {req.prompt[:80]!r}")
            try:
                self._serve(req)
            except Exception:  # a bug must not stop the worker; the request still gets an answer
                if self._closing.is_set() or not self.context.ok():
                    return
                self.get_logger().error(f"{req.request_id}: internal error\n{traceback.format_exc()}")
                self._outbox.put((req, self._internal_error(req)))

    def _internal_error(self, req: GraspRequest) -> GraspReply:
        return failure(req.request_id, req.prompt, self._fallback_header(), "internal error in the grasp node; "
                       "see its log")

    # --- publisher thread -----------------------------------------------------------------
    def _send(self) -> None:
        """Publish the replies the worker and the executor queue, one after another in their order."""
        while (item := self._outbox.get()) is not None:
            req, reply = item
            del item
            sent: list[str] = []
            try:
                self._publish(req, reply, sent)
            except Exception:  # a bug must not stop the publisher; the request still gets one result
                if self._closing.is_set() or not self.context.ok():
                    return  # publishing failed because the node is shutting down
                self.get_logger().error(f"{req.request_id}: internal error\n{traceback.format_exc()}")
                if RESULT not in sent:
                    self._publish(req, self._internal_error(req), sent)
            del req, reply
            release_free_memory()  # the request's clouds and messages

    def _serve(self, req: GraspRequest) -> None:
        opts = RequestOptions.from_values(params.values(self, PARAMS))
        cloud = self.clouds.wait_newer(req.received - opts.max_cloud_age_s, req.received + opts.cloud_wait_timeout_s)
        if self._closing.is_set():
            return
        if cloud is None:
            _, received = self.clouds.latest()
            age = None if received == float("-inf") else time.monotonic() - received
            self._outbox.put((req, failure(req.request_id, req.prompt, self._fallback_header(),
                                           no_cloud_error(self._cloud_sub.topic_name, opts, age,
                                                          self._qos_hint()))))
            return
        header = self._header(cloud)
        try:
            reply = serve(self.pipeline, cloud, req.prompt, req.request_id, opts)
        except InferenceProcessError as exc:
            if self._closing.is_set():
                return
            self.get_logger().error(f"{req.request_id}: {exc}")
            reply = failure(req.request_id, req.prompt, header, "the inference process failed on "
                            "this request; it restarts for the next one (see the node's log)")
        finally:
            self._log_restart()
        self._outbox.put((req, reply))

    def _publish(self, req: GraspRequest, reply: GraspReply, sent: list[str]) -> None:
        """Publish every output of the reply (appending each topic to ``sent``), and log it."""
        latency = time.monotonic() - req.received
        for topic, msg in reply.outputs(latency, self.get_name(), max_callback_delay_ms=self.delay.take_ms()):
            self.pubs[topic].publish(msg)
            sent.append(topic)
        done = f"{len(reply.result['grasps'])} grasps in {latency:.2f} s" if reply.level == "OK" else reply.summary
        log_at(self.get_logger(), reply.level, f"{req.request_id}: {done}")

    # --- helpers --------------------------------------------------------------------------
    def _qos_hint(self) -> str:
        """What to change when a publisher on the cloud topic now offers a QoS this node's
        subscription cannot match (its clouds never arrive); empty when none does."""
        topic = self._cloud_sub.topic_name
        mine = self._cloud_sub.qos_profile
        checks = (qos_check_compatible(info.qos_profile, mine) for info in self.get_publishers_info_by_topic(topic))
        why = [reason.removeprefix("ERROR: ").strip(" ;") for level, reason in checks
               if level == QoSCompatibility.ERROR]
        if not why:
            return ""
        return (f"{len(why)} publisher(s) on {topic} offer a QoS this node cannot match ({why[0]}); "
                f"set cloud_qos to match them (now {self.get_parameter('cloud_qos').value}; sensor_data "
                f"takes best-effort cameras)")

    def _log_restart(self) -> None:
        """Log when the inference process was started again (the previous one died)."""
        pid = self.pipeline.pid
        if pid is not None and pid != self._inference_pid:
            self._inference_pid = pid
            self.get_logger().warning(f"model reloaded in {self.pipeline.load_seconds:.1f} s by inference "
                                      f"process {pid}: the previous one died")

    def _header(self, cloud: PointCloud2) -> Header:
        """The cloud's header; an empty frame_id becomes default_frame_id, with a warning."""
        default = self.get_parameter("default_frame_id").value
        if not cloud.header.frame_id.strip():
            self.get_logger().warning(f"the cloud has no frame_id; using default_frame_id {default!r}",
                                      throttle_duration_sec=10.0)
        return output_header(cloud.header, default)

    def _fallback_header(self) -> Header:
        """For answers without a cloud of their own: the latest cloud's header, else now in default_frame_id."""
        cloud, _ = self.clouds.latest()
        if cloud is not None:
            return self._header(cloud)
        return Header(stamp=self.get_clock().now().to_msg(), frame_id=self.get_parameter("default_frame_id").value)

    def destroy_node(self) -> None:
        """Stop the worker and the inference process (a request in hand is dropped), let the publisher
        send what the worker made, then destroy the node."""
        self._closing.set()
        self.requests.close()
        self.clouds.close()
        self.pipeline.close()
        if self._worker.is_alive():
            self._worker.join(timeout=30.0)
        self._outbox.put(None)
        if self._publisher.is_alive():
            self._publisher.join(timeout=30.0)
        super().destroy_node()


main = node_main("t2g-grasp-node", "Text2Grasp grasp node: part-aware hand grasps for point clouds.",
                 GraspNode, NODE_NAME, PARAMS)


if __name__ == "__main__":
    raise SystemExit(main())
