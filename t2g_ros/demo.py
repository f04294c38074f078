"""``t2g-ros-demo``: the main job over ROS 2, as a user's robot stack would run it.

Starts ``t2g-launch`` (grasp node + task node) as its own process, then from
this process publishes the embedded demo cloud on ``object_cloud`` (best
effort, like a depth camera, at 5 Hz) and the prompt on ``grasp_prompt``,
receives ``grasps/result``, ``grasps/joint_states``, ``grasps/poses``,
``grasps/markers`` and the gripper grasps (``grasps/gripper_poses``,
``grasps/gripper_markers``), draws the received hand meshes and grippers on
the cloud and prints a summary with the latency from prompt to result. A private ROS domain is used
unless ROS_DOMAIN_ID is set, so the demo never talks to other robots.
"""
from __future__ import annotations

import argparse
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import rclpy
from geometry_msgs.msg import PoseArray
from sensor_msgs.msg import JointState
from std_msgs.msg import Header, String
from visualization_msgs.msg import Marker, MarkerArray

from msg_adapters.point_cloud2 import create_cloud_xyz32
from t2g_core.data.examples import DEMO_FRAME_ID, DEMO_PROMPT, demo_cloud
from t2g_ros import qos

OUTPUTS = {"grasps/result": String, "grasps/joint_states": JointState, "grasps/poses": PoseArray,
           "grasps/markers": MarkerArray, "grasps/gripper_poses": PoseArray, "grasps/gripper_markers": MarkerArray}


def _meshes_from_markers(msg: MarkerArray) -> list[np.ndarray]:
    """Hand meshes (T*3, 3) triangle soups from the TRIANGLE_LIST markers, best first."""
    tris = [m for m in msg.markers if m.type == Marker.TRIANGLE_LIST and m.action == Marker.ADD]
    tris.sort(key=lambda m: m.id)
    return [np.array([[p.x, p.y, p.z] for p in m.points]) for m in tris]


def _grippers_from_markers(msg: MarkerArray | None) -> dict[int, list]:
    """Per hand rank, the gripper's CUBE markers as box meshes (vertices, faces, colour)."""
    import trimesh
    from scipy.spatial.transform import Rotation

    out: dict[int, list] = {}
    for m in (msg.markers if msg is not None else []):
        if m.type == Marker.CUBE and m.action == Marker.ADD:
            box = trimesh.creation.box(extents=[m.scale.x, m.scale.y, m.scale.z])
            q = m.pose.orientation
            verts = Rotation.from_quat([q.x, q.y, q.z, q.w]).apply(box.vertices) + [m.pose.position.x,
                                                                                    m.pose.position.y, m.pose.position.z]
            out.setdefault(m.id // 3, []).append((verts, box.faces, (m.color.r, m.color.g, m.color.b, m.color.a)))
    return out


def _picture(cloud: np.ndarray, soups: list[np.ndarray], out: Path, title: str,
             grippers: dict[int, list] | None = None) -> Path:
    from t2g_core.viz import palette
    from t2g_core.viz.grid import render_grid
    from t2g_core.viz.scene import Scene

    colours = palette.rank_colours(max(len(soups), 2))
    pts = [(cloud, palette.OBJECT)]
    cells = [Scene(points=pts, title="object_cloud")]
    for r, soup in enumerate(soups[:4]):
        faces = np.arange(len(soup)).reshape(-1, 3)
        boxes = (grippers or {}).get(r, [])
        cells.append(Scene(meshes=[(soup, faces, colours[r]), *boxes], points=pts,
                           title=f"grasps/markers #{r}" + (" + gripper" if boxes else "")))
    return render_grid([cells], out, cell_size=(320, 320), title=title)


def node_arguments(node_args: str, seed: int) -> list[str]:
    """t2g-launch's arguments: the user's ``--node-args`` plus ``-p seed:=SEED`` (a seed they give wins)."""
    out = node_args.split()
    if not any(a.startswith("seed:=") for a in out):
        out += ([] if "--ros-args" in out else ["--ros-args"]) + ["-p", f"seed:={seed}"]
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="t2g-ros-demo", description=__doc__.split("\n\n")[0])
    ap.add_argument("--prompt", default=DEMO_PROMPT)
    ap.add_argument("--out", default="out/ros_demo")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds to wait for the result")
    ap.add_argument("--node-args", default="", help="extra arguments for t2g-launch, e.g. '--ros-args -p num_grasps:=8'")
    ap.add_argument("--seed", type=int, default=0, help="the grasp node's seed, so runs repeat (-1: a new one each run)")
    args = ap.parse_args(argv)
    env = dict(os.environ)
    env.setdefault("ROS_DOMAIN_ID", str(random.randint(120, 220)))
    os.environ["ROS_DOMAIN_ID"] = env["ROS_DOMAIN_ID"]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    launch = Path(sys.executable).with_name("t2g-launch")
    cmd = [str(launch) if launch.exists() else "t2g-launch", *node_arguments(args.node_args, args.seed)]
    print(f"starting {' '.join(cmd)} (ROS_DOMAIN_ID={env['ROS_DOMAIN_ID']})", flush=True)
    server = subprocess.Popen(cmd, env=env)
    try:
        return _client(args, out, server)
    finally:
        if server.poll() is None:
            server.send_signal(signal.SIGINT)
            try:
                server.wait(timeout=20)
            except subprocess.TimeoutExpired:
                server.kill()


def _client(args, out: Path, server: subprocess.Popen) -> int:
    rclpy.init()
    node = rclpy.create_node("t2g_ros_demo_client")
    got: dict[str, object] = {}
    t_prompt = [0.0]
    t_result = [0.0]

    def keep(topic):
        def cb(msg):
            if topic == "grasps/result":
                t_result[0] = time.perf_counter()
            got[topic] = msg
        return cb

    for topic, kind in OUTPUTS.items():
        node.create_subscription(kind, topic, keep(topic), qos.LATCHED)
    pub_cloud = node.create_publisher(type(create_cloud_xyz32(Header(), np.zeros((1, 3)))), "object_cloud",
                                      qos.SENSOR_DATA)
    pub_prompt = node.create_publisher(String, "grasp_prompt", qos.RELIABLE)
    cloud = demo_cloud()
    try:
        print("waiting for the grasp node (it loads the models first) ...", flush=True)
        deadline = time.monotonic() + args.timeout
        while pub_prompt.get_subscription_count() == 0 or pub_cloud.get_subscription_count() == 0:
            if server.poll() is not None or time.monotonic() > deadline:
                print("t2g-ros-demo: the grasp node did not come up", file=sys.stderr)
                return 1
            rclpy.spin_once(node, timeout_sec=0.2)
        sent_prompt = False
        next_cloud = 0.0
        while "grasps/result" not in got or len(got) < len(OUTPUTS):
            now = time.monotonic()
            if now > deadline or server.poll() is not None:
                print(f"t2g-ros-demo: no complete answer (got {sorted(got)})", file=sys.stderr)
                return 1
            if now >= next_cloud:  # a depth camera streams clouds
                header = Header(frame_id=DEMO_FRAME_ID, stamp=node.get_clock().now().to_msg())
                pub_cloud.publish(create_cloud_xyz32(header, cloud.astype(np.float32)))
                next_cloud = now + 0.2
                if not sent_prompt:
                    time.sleep(0.3)
                    pub_prompt.publish(String(data=args.prompt))
                    t_prompt[0] = time.perf_counter()
                    sent_prompt = True
                    print(f"published the demo cloud ({len(cloud)} points, frame {DEMO_FRAME_ID}) and "
                          f"{args.prompt!r}", flush=True)
            rclpy.spin_once(node, timeout_sec=0.05)
        end = time.monotonic() + 2.0
        while time.monotonic() < end and len(got) < len(OUTPUTS):
            rclpy.spin_once(node, timeout_sec=0.05)
        return _report(out, cloud, got, t_result[0] - t_prompt[0])
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def _report(out: Path, cloud, got, latency_s: float) -> int:
    result = json.loads(got["grasps/result"].data)
    (out / "result.json").write_text(json.dumps(result, indent=2))
    if not result["ok"]:
        print(f"the grasp node answered ok=false: {result['error']}", file=sys.stderr)
        return 1
    soups = _meshes_from_markers(got["grasps/markers"]) if "grasps/markers" in got else []
    parts = [g["scores"].get("contact_part") for g in result["grasps"]]
    on_part = 100.0 * np.mean([p == result["part"] for p in parts]) if parts else 0.0
    grippers = _grippers_from_markers(got.get("grasps/gripper_markers"))
    png = _picture(cloud, soups, out / "ros_demo.png",
                   f"{result['prompt']!r} over ROS 2: {len(result['grasps'])} grasps, "
                   f"{on_part:.0f} % touch the {result['part']} most", grippers)
    pipe = result["timings"].get("total", float("nan"))
    print(f"received grasps/result ({len(result['grasps'])} grasps, frame {result['frame_id']}), "
          f"grasps/joint_states ({len(got['grasps/joint_states'].name)} joints), "
          f"grasps/poses ({len(got['grasps/poses'].poses)} poses), grasps/markers ({len(soups)} hands)")
    print(f"part {result['part']!r} of the {result['category']}: {on_part:.0f} % of the grasps touch it most")
    valid = [g["rank"] for g in result["grasps"] if g.get("gripper", {}).get("valid")]
    if "grasps/gripper_poses" in got:
        print(f"grasps/gripper_poses: {len(got['grasps/gripper_poses'].poses)} gripper grasps (hand ranks {valid}), "
              f"grasps/gripper_markers ({len(grippers)} grippers); pose: x closing, z approach")
    print(f"latency prompt -> result {latency_s:.2f} s (pipeline {pipe:.2f} s: "
          + ", ".join(f"{k} {v:.2f}" for k, v in result["timings"].items() if k != "total") + ")")
    print(f"wrote {png} and {out / 'result.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
