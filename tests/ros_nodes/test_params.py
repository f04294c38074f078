"""Parameter tables: descriptors, checks, and declaration on a node (in this process, no peers)."""
import pytest
import rclpy
from rclpy.exceptions import ParameterException
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions

from msg_adapters.grasp_request import RequestOptions
from t2g_core.errors import InputError
from t2g_ros import params
from t2g_ros.params import ParamSpec

SPECS = (
    ParamSpec("count", 5, "how many", bounds=(1, 10)),
    ParamSpec("age_s", 1.5, "how old", bounds=(0.0, 60.0)),
    ParamSpec("mode", "fast", "how", choices=("fast", "slow")),
    ParamSpec("name", "x", "what", check=lambda v: None if v.strip() else "name must not be empty"),
    ParamSpec("device", "cpu", "where", choices=("cpu", "cuda"), read_only=True),
)
COUNT, AGE, MODE, NAME, DEVICE = SPECS


def test_descriptors():
    d = COUNT.descriptor()
    assert (d.integer_range[0].from_value, d.integer_range[0].to_value) == (1, 10) and not d.dynamic_typing
    d = AGE.descriptor()
    assert d.dynamic_typing and (d.floating_point_range[0].from_value, d.floating_point_range[0].to_value) == (0, 60)
    assert MODE.descriptor().additional_constraints == "one of: fast, slow"
    assert DEVICE.descriptor().read_only and not MODE.descriptor().read_only
    assert COUNT.descriptor().description == "how many"


@pytest.mark.parametrize("spec,value,expected", [
    (MODE, "fast", None), (MODE, "medium", "mode must be one of fast, slow"),
    (AGE, 2, None), (AGE, 2.5, None), (AGE, "soon", "must be a number"), (AGE, True, "must be a number"),
    (AGE, 61, "must be in 0..60"), (NAME, " ", "name must not be empty"), (NAME, "y", None),
])
def test_reasons(spec, value, expected):
    got = spec.reason(value)
    assert got == expected if expected is None else expected in got


def test_checked_applies_the_node_checks_without_a_node():
    assert params.checked(SPECS, {"count": 3, "age_s": 2}) == {"count": 3, "age_s": 2.0}
    for values, pattern in (({"count": 0}, "count must be in 1..10"), ({"count": "3"}, "must be of type int"),
                            ({"count": True}, "must be of type int"), ({"mode": "medium"}, "mode must be one of"),
                            ({"age_s": 61}, "must be in 0..60"), ({"colour": "red"}, "unknown setting 'colour'")):
        with pytest.raises(InputError, match=pattern):
            params.checked(SPECS, values)


def test_the_grasp_node_defaults_are_the_request_defaults():
    defaults = RequestOptions()
    request = {s.name: s.default for s in params.GRASP_PARAMS if hasattr(defaults, s.name)}
    assert RequestOptions.from_values(request) == defaults
    assert set(request) == set(RequestOptions.__dataclass_fields__)  # every request setting is a parameter


def test_help_lists_every_parameter():
    text = params.help_text("my_node", SPECS)
    assert "my_node" in text
    for spec in SPECS:
        assert f"  {spec.name} (" in text
    assert "1..10" in text and "fast|slow" in text and "read-only" in text


@pytest.fixture
def context_for():
    made = []

    def make(*ros_args):
        ctx = rclpy.Context()
        rclpy.init(context=ctx, args=["test", "--ros-args", *ros_args], signal_handler_options=SignalHandlerOptions.NO)
        node = rclpy.create_node("t2g_params_test", context=ctx)
        made.append((ctx, node))
        return node
    yield make
    for ctx, node in made:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)


def test_declare_applies_overrides_and_checks_changes(context_for):
    node = context_for("-p", "count:=7", "-p", "age_s:=3")  # an integer for a float parameter
    params.declare(node, SPECS)
    values = params.values(node, SPECS)
    assert values == {"count": 7, "age_s": 3.0, "mode": "fast", "name": "x", "device": "cpu"}
    assert isinstance(values["age_s"], float)
    refused = node.set_parameters([Parameter("mode", value="medium"), Parameter("count", value=11),
                                   Parameter("device", value="cuda"), Parameter("age_s", value="x")])
    assert [r.successful for r in refused] == [False] * 4
    assert "mode must be one of" in refused[0].reason and "read-only" in refused[2].reason
    assert node.set_parameters([Parameter("mode", value="slow")])[0].successful
    assert params.values(node, SPECS)["mode"] == "slow"


@pytest.mark.parametrize("override", ["mode:=medium", "count:=0", "age_s:=-1", "count:=ten"])
def test_a_bad_start_value_is_refused(context_for, override):
    node = context_for("-p", override)
    with pytest.raises(ParameterException):
        params.declare(node, SPECS)


def _no_more_than_count(values):
    return None if values["age_s"] <= values["count"] else "age_s must not exceed count"


def test_a_joint_check_sees_the_values_the_node_would_have(context_for):
    node = context_for("-p", "count:=3")
    params.declare(node, SPECS, _no_more_than_count)
    refused = node.set_parameters([Parameter("age_s", value=4.0)])[0]  # 4 > the start value 3
    assert not refused.successful and refused.reason == "age_s must not exceed count"
    assert params.values(node, SPECS)["age_s"] == 1.5  # nothing changed
    # both together are fine, though either alone would not be
    assert node.set_parameters_atomically([Parameter("count", value=8), Parameter("age_s", value=6.0)]).successful
    assert not node.set_parameters([Parameter("count", value=5)])[0].successful  # 6 > 5


def test_a_joint_check_refuses_bad_start_values(context_for):
    node = context_for("-p", "age_s:=9.0")  # above the default count 5
    with pytest.raises(ParameterException):
        params.declare(node, SPECS, _no_more_than_count)


DOWN = ParamSpec("down", (0.0, 0.0, -1.0), "where", check=lambda v: None if any(v) else "down must not be zero")


@pytest.mark.parametrize("value,expected", [
    ([0, 1, 0], None), ((0.5, 0.0, -1.0), None), ([0.0, 0.0], "must be a list of 3 numbers"),
    ("0 0 1", "must be a list of 3 numbers"), ([True, 0.0, 0.0], "must be a list of 3 numbers"),
    ([0.0, 0.0, 0.0], "down must not be zero"),
])
def test_a_vector_parameter_takes_that_many_numbers(value, expected):
    got = DOWN.refusal(value)
    assert got == expected if expected is None else expected in got


def test_a_vector_parameter_on_a_node(context_for):
    node = context_for("-p", "down:=[0, 1, 0]")  # integers for floats, as ROS reads them
    params.declare(node, (DOWN,))
    assert params.values(node, (DOWN,)) == {"down": (0.0, 1.0, 0.0)}
    assert not node.set_parameters([Parameter("down", value=[0.0, 0.0, 0.0])])[0].successful
    assert node.set_parameters([Parameter("down", value=[1.0, 0.0, 0.0])])[0].successful
    assert params.values(node, (DOWN,)) == {"down": (1.0, 0.0, 0.0)}
    assert params.checked((DOWN,), {"down": [0, 0, 2]}) == {"down": (0.0, 0.0, 2.0)}
    assert "down (float[3], default (0.0, 0.0, -1.0))" in params.help_text("n", (DOWN,))


def test_the_grasp_node_refuses_an_impossible_gripper(context_for):
    node = context_for()
    params.declare(node, params.GRASP_PARAMS, params.grasp_joint_check)
    # fingers shorter than the default palm offset (0.045 m): the palm would sit past the fingertips
    refused = node.set_parameters([Parameter("gripper_finger_depth", value=0.04)])[0]
    assert not refused.successful and "palm_offset" in refused.reason and "finger_depth" in refused.reason
    assert node.set_parameters_atomically([Parameter("gripper_finger_depth", value=0.04),
                                           Parameter("gripper_palm_offset", value=0.03)]).successful
    with pytest.raises(ParameterException):
        params.declare(context_for("-p", "gripper_palm_offset:=0.2"), params.GRASP_PARAMS, params.grasp_joint_check)
