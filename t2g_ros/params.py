"""Node parameters from one table: declared with descriptions, ranges and choices, checked
both at start (``--ros-args -p k:=v``, ``--params-file``) and on every run-time change.
:data:`GRASP_PARAMS` is the grasp node's table; ``t2g bag run`` checks its
options against it (:func:`checked`), so a setting means the same in both.

rclpy enforces a spec's type, integer ``bounds`` (IntegerRange) and
``read_only``; the on-set callback installed here adds ``choices``, float
bounds and any ``check`` function, and rejects a bad value with a reason the
caller sees (``SetParametersResult.reason``). Installed before declaring, the
callback checks the values given at start too (a bad one stops the node).
Float parameters also take integers (``-p max_cloud_age_s:=2``, which ROS
reads as an integer); :func:`values` gives them as floats. A parameter whose
default is a tuple of floats is a fixed-length vector (``-p gravity:=[0.0,1.0,0.0]``,
integers accepted too), given as a tuple of floats.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence, Union

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter

from msg_adapters.grasp_markers import COLOR_BY
from msg_adapters.grasp_request import RequestOptions
from t2g_core.errors import InputError
from t2g_core.metrics.simulation import gravity_vector
from t2g_core.pipeline.text2grasp import MAX_CANDIDATES_PER_GRASP, MAX_DORSAL_WEIGHT
from t2g_ros.qos import CLOUD

Value = Union[bool, int, float, str, tuple[float, ...]]


@dataclass(frozen=True)
class ParamSpec:
    """One parameter: its default fixes its type (int, float, str, bool, or a tuple of floats: a
    vector of that length).

    bounds: inclusive (low, high) for int and float parameters. choices: the
    allowed strings. check: extra test, returns a reason for a bad value or
    None. read_only: needs a restart (rclpy refuses run-time changes).
    """

    name: str
    default: Value
    description: str
    bounds: tuple[float, float] | None = None
    choices: tuple[str, ...] = ()
    read_only: bool = False
    check: Callable[[Value], str | None] | None = None

    @property
    def is_vector(self) -> bool:
        return isinstance(self.default, tuple)

    def coerce(self, value: Any) -> Value:
        """An accepted value as this parameter's type: floats (and vectors of them) as floats."""
        if self.is_vector:
            return tuple(float(x) for x in value)
        return float(value) if isinstance(self.default, float) else value

    def descriptor(self) -> ParameterDescriptor:
        # Floats and vectors are dynamically typed so that integers are accepted; on_set keeps them numbers.
        d = ParameterDescriptor(name=self.name, description=self.description, read_only=self.read_only,
                                dynamic_typing=isinstance(self.default, (float, tuple)))
        if self.choices:
            d.additional_constraints = f"one of: {', '.join(self.choices)}"
        if self.bounds is not None:
            low, high = self.bounds
            if isinstance(self.default, int):
                d.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=1)]
            else:
                d.floating_point_range = [FloatingPointRange(from_value=float(low), to_value=float(high))]
        return d

    def reason(self, value: Value) -> str | None:
        """Why ``value`` is refused (choices, float type and bounds, vector length, check), or None."""
        if self.is_vector:
            if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != len(self.default) \
                    or any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in value):
                return f"{self.name} must be a list of {len(self.default)} numbers, got {value!r}"
        elif isinstance(self.default, float):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                return f"{self.name} must be a number, got {value!r}"
            if self.bounds is not None and not self.bounds[0] <= value <= self.bounds[1]:
                return f"{self.name} must be in {self.bounds[0]:g}..{self.bounds[1]:g}, got {value!r}"
        if self.choices and value not in self.choices:
            return f"{self.name} must be one of {', '.join(self.choices)}, got {value!r}"
        return self.check(value) if self.check else None

    def refusal(self, value: Value) -> str | None:
        """As :meth:`reason`, plus the checks rclpy makes on a node (type, integer bounds)."""
        kind = float if isinstance(self.default, float) else type(self.default)
        if kind not in (float, tuple) and (type(value) is not kind):
            return f"{self.name} must be of type {kind.__name__}, got {value!r}"
        if kind is int and self.bounds is not None and not self.bounds[0] <= value <= self.bounds[1]:
            return f"{self.name} must be in {int(self.bounds[0])}..{int(self.bounds[1])}, got {value!r}"
        return self.reason(value)

    def help_line(self) -> str:
        kind = f"float[{len(self.default)}]" if self.is_vector else type(self.default).__name__
        limits = ""
        if self.choices:
            limits = f", one of {'|'.join(self.choices)}"
        elif self.bounds is not None:
            low, high = self.bounds if isinstance(self.default, float) else map(int, self.bounds)
            limits = f", {low}..{high}"
        ro = ", read-only" if self.read_only else ""
        return f"  {self.name} ({kind}, default {self.default!r}{limits}{ro}): {self.description}"


#: A test of several parameters together: their values by name -> a reason to refuse them, or None.
JointCheck = Callable[[Mapping[str, Value]], Union[str, None]]


def declare(node: Node, specs: Sequence[ParamSpec], joint: JointCheck | None = None) -> None:
    """Install the checking callback, then declare every parameter (start-up overrides applied).

    joint: a test of the values together (e.g. a gripper whose palm lies behind its fingertips),
    run on every change with the values the node would then have.

    :raises rclpy.exceptions.ParameterException: a value given at start is refused.
    """
    by_name = {s.name: s for s in specs}

    def on_set(params: list[Parameter]) -> SetParametersResult:
        for p in params:
            spec = by_name.get(p.name)
            why = spec.reason(p.value) if spec is not None else None
            if why:
                return SetParametersResult(successful=False, reason=why)
        if joint is not None:
            # at start the parameters are being declared: those not yet declared have their defaults
            after = {s.name: node.get_parameter(s.name).value if node.has_parameter(s.name) else s.default
                     for s in specs}
            after.update({p.name: p.value for p in params if p.name in by_name})
            why = joint(after)
            if why:
                return SetParametersResult(successful=False, reason=why)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(on_set)
    node.declare_parameters("", [(s.name, list(s.default) if s.is_vector else s.default, s.descriptor())
                                 for s in specs])


def values(node: Node, specs: Sequence[ParamSpec]) -> dict[str, Value]:
    """The current value of every parameter, by name (float parameters as floats, vectors as tuples)."""
    return {s.name: s.coerce(node.get_parameter(s.name).value) for s in specs}


def help_text(node_name: str, specs: Sequence[ParamSpec]) -> str:
    """A parameter list for ``--help``."""
    lines = [f"parameters of {node_name} (set with --ros-args -p NAME:=VALUE or --params-file FILE):"]
    return "\n".join(lines + [s.help_line() for s in specs])


def checked(specs: Sequence[ParamSpec], values: Mapping[str, Any]) -> dict[str, Value]:
    """``values`` checked as a node with ``specs`` checks them (float ones as floats).

    :raises InputError: a name is not in ``specs`` or a value is refused (the message says which).
    """
    by_name = {s.name: s for s in specs}
    out = {}
    for name, value in values.items():
        spec = by_name.get(name)
        if spec is None:
            raise InputError(f"unknown setting {name!r}; known: {', '.join(by_name)}")
        why = spec.refusal(value)
        if why:
            raise InputError(why)
        out[name] = spec.coerce(value)
    return out


def _frame_id(value: Any) -> str | None:
    return None if value.strip() else "default_frame_id must not be empty"


def _gravity(value: Any) -> str | None:
    try:
        gravity_vector(value)
    except InputError:
        return f"gravity must be a non-zero, finite direction, got {list(value)!r}"
    return None


def grasp_joint_check(values: Mapping[str, Value]) -> str | None:
    """Why the grasp node's parameters ``values`` cannot serve a request together (the gripper
    they describe is impossible), or None."""
    try:
        RequestOptions.from_values(values).validated()
    except InputError as exc:
        return str(exc)
    return None


GRASP_NODE_NAME = "t2g_grasp_node"
_R = RequestOptions()  # the request settings' defaults
#: The grasp node's parameters; the request settings among them are RequestOptions' fields.
GRASP_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("hand", "openhand", "hand model: the shipped open hand, or MANO from your own file",
              choices=("openhand", "mano"), read_only=True),
    ParamSpec("mano_path", "", "MANO_RIGHT.pkl or its folder, for hand 'mano' "
              "(empty: $T2G_MANO_PATH or $MANO_MODEL_DIR)", read_only=True),
    ParamSpec("checkpoint_dir", "", "folder of trained checkpoints (empty: the shipped ones)", read_only=True),
    ParamSpec("device", "cpu", "torch device for inference", choices=("cpu", "cuda"), read_only=True),
    ParamSpec("num_grasps", _R.num_grasps, "grasps per request, ranked best first", bounds=(1, 256)),
    ParamSpec("preset", _R.preset, "pipeline settings: fast (few DDIM steps, optimisation that stops when "
              "converged) or paper (DDPM over T = 100 steps, 200 iterations)", choices=("fast", "paper")),
    ParamSpec("diffusion_steps", _R.diffusion_steps, "denoising steps (0: the preset's; fewer: faster, coarser)",
              bounds=(0, 100)),
    ParamSpec("opt_iterations", _R.opt_iterations, "contact optimisation iterations (-1: the preset's; 0: none)",
              bounds=(-1, 1000)),
    ParamSpec("candidates_per_grasp", _R.candidates_per_grasp, "grasps optimised per grasp published; the best "
              "are kept (0: the preset's; 1: fastest)", bounds=(0, MAX_CANDIDATES_PER_GRASP)),
    ParamSpec("hold_check", _R.hold_check, "simulate each candidate holding the object against gravity and "
              "publish the ones that hold first (about 20 ms per candidate)"),
    ParamSpec("gravity", _R.gravity, "direction of gravity in the cloud's frame, for hold_check (any length; "
              "a camera optical frame held level: [0.0, 1.0, 0.0])", check=_gravity),
    ParamSpec("top_up", _R.top_up, "a second round of candidates when too few of the first touch the named part "
              "(small parts: twice the time, more grasps on them)"),
    ParamSpec("dorsal_weight", _R.dorsal_weight, "weight of the optimiser's term keeping the back of the hand "
              "off the object (0: off; 30: more grasps touch with the palm and finger pads and penetrate less, "
              "a few more let the object slip)", bounds=(0.0, MAX_DORSAL_WEIGHT)),
    ParamSpec("seed", _R.seed, "random seed of each request (-1: a new random one each time)",
              bounds=(-1, 2**31 - 1)),
    ParamSpec("cloud_qos", "sensor_data", "QoS of the object_cloud subscription (best effort or reliable)",
              choices=tuple(CLOUD), read_only=True),
    ParamSpec("max_cloud_age_s", _R.max_cloud_age_s, "a prompt uses the latest cloud if received at most this "
              "long before the prompt, by this node's clock (both stamped when the middleware received "
              "them, so a busy executor does not age the cloud)", bounds=(0.0, 3600.0)),
    ParamSpec("cloud_wait_timeout_s", _R.cloud_wait_timeout_s, "else it waits this long for the next cloud",
              bounds=(0.0, 600.0)),
    ParamSpec("default_frame_id", _R.default_frame_id, "frame_id for clouds that have none", check=_frame_id),
    ParamSpec("joint_name_prefix", _R.joint_name_prefix, "prefix of the names on grasps/joint_states"),
    ParamSpec("marker_color_by", _R.marker_color_by, "colour of the hand markers, best green to worst red",
              choices=COLOR_BY),
    ParamSpec("max_points", _R.max_points, "clouds with more points are refused; big ones are subsampled",
              bounds=(100, 50_000_000)),
    ParamSpec("queue_size", 1, "prompts pending while one runs; a newer prompt pushes out the oldest",
              bounds=(1, 10)),
    ParamSpec("gripper_max_width", _R.gripper_max_width, "the gripper's widest opening between its pads, m "
              "(Franka Hand 0.08; Robotiq 2F-85 0.085, 2F-140 0.14)", bounds=(0.005, 0.5)),
    ParamSpec("gripper_finger_depth", _R.gripper_finger_depth, "length of the gripper's fingers from its palm, m",
              bounds=(0.005, 0.3)),
    ParamSpec("gripper_palm_offset", _R.gripper_palm_offset, "distance from the grasp centre back to the "
              "gripper's palm, m (less than gripper_finger_depth)", bounds=(0.001, 0.3)),
    ParamSpec("gripper_min_part_confidence", _R.gripper_min_part_confidence, "a gripper grasp closes on the named "
              "part only where the segmenter is at least this sure of it (0: its label alone)", bounds=(0.0, 1.0)),
)
