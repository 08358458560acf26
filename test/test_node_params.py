# Copyright 2026 The region_tracking Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""ros/parameters.declare_parameters: descriptors with ranges, int-for-float, reasons."""

import array
from dataclasses import dataclass

import pytest
from rcl_interfaces.msg import ParameterType
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from region_tracking.core.params import param
from region_tracking.ros.parameters import (add_combination_check, declare_parameters, descriptor,
                                            param_specs, ParameterError)

pytestmark = pytest.mark.ros


@dataclass
class DemoConfig:
    """A config as the nodes' are."""

    rate: float = param(2.0, 'Update rate.', unit='Hz', low=0.0, high=100.0, low_open=True)
    count: int = param(3, 'Things.', low=0, high=10)
    mode: str = param('a', 'Mode.', choices=('a', 'b'))
    reach: float = param(-1.0, 'Radio range.', unit='m', low=0.0, high=1e6, low_open=True,
                         special=(-1.0,))
    box: list = param([0.0, 0.0, 5.0, 5.0], 'Box.', unit='m', low=-1e6, high=1e6, length=4)
    frame: str = param('map', 'Frame.', read_only=True)


@pytest.fixture
def context(ros_env):
    """Yield an rclpy context in the test's own domain."""
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=ros_env.domain_id)
    try:
        yield ctx
    finally:
        rclpy.try_shutdown(context=ctx)


def make_node(context, overrides=()):
    return Node('demo', context=context, parameter_overrides=list(overrides))


def test_descriptor_carries_range_unit_and_choices():
    rate, count, mode, reach, box, frame = (descriptor(s) for s in param_specs(DemoConfig))
    assert rate.floating_point_range[0].from_value == 0.0
    assert rate.floating_point_range[0].to_value == 100.0
    assert rate.floating_point_range[0].step == 0.0
    assert 'Unit: Hz' in rate.description and '(0, 100]' in rate.description
    assert rate.additional_constraints == '(0, 100]'
    assert count.integer_range[0].from_value == 0 and count.integer_range[0].to_value == 10
    assert mode.additional_constraints == 'one of [a, b]' and not mode.floating_point_range
    assert reach.floating_point_range[0].from_value == -1.0     # closest closed range
    assert 'or -1' in reach.additional_constraints
    assert not box.floating_point_range and 'Length: 4' in box.description
    assert frame.read_only


def test_whole_numbers_accepted_for_floats_at_start_and_at_run_time(context):
    node = make_node(context, [Parameter('rate', value=5),
                               Parameter('box', value=[0, 0, 10, 10])])
    changes = []
    values = declare_parameters(node, DemoConfig, on_change=changes.append)
    try:
        assert values['rate'] == 5.0 and isinstance(values['rate'], float)
        assert values['box'] == [0.0, 0.0, 10.0, 10.0]
        assert node.describe_parameter('rate').type == ParameterType.PARAMETER_DOUBLE
        result = node.set_parameters([Parameter('rate', value=7)])[0]
        assert result.successful, result.reason
        assert values['rate'] == 7.0 and isinstance(values['rate'], float)
        assert node.get_parameter('rate').value == 7.0
        assert changes == [{'rate': 7.0}]
    finally:
        node.destroy_node()


#: Outside a descriptor's closed range or of the wrong type: refused by rclpy itself, before
#: any on-set callback, in its own words (ours cannot come first without rclpy internals).
RCLPY_OUT_OF_RANGE = 'Parameter {name} out of range'
RCLPY_WRONG_TYPE = 'Wrong parameter type'


@pytest.mark.parametrize('name, value, words', [
    ('rate', -1, RCLPY_OUT_OF_RANGE), ('rate', 1e308, RCLPY_OUT_OF_RANGE),
    ('count', 11, RCLPY_OUT_OF_RANGE), ('rate', 'fast', RCLPY_WRONG_TYPE),
    ('rate', 0, "parameter 'rate' must be in (0, 100]"), ('reach', 0.0, "parameter 'reach'"),
    ('reach', 0.0, 'or -1'), ('mode', 'c', "parameter 'mode' must be one of"),
    ('box', [0.0, 1.0], "parameter 'box' must be a list of 4")])
def test_bad_run_time_value_refused_with_a_reason(context, name, value, words):
    node = make_node(context)
    values = declare_parameters(node, DemoConfig)
    try:
        result = node.set_parameters([Parameter(name, value=value)])[0]
        assert not result.successful
        assert words.replace('{name}', name) in result.reason, result.reason
        assert values[name] == node.get_parameter(name).value
    finally:
        node.destroy_node()


def test_read_only_refused_by_rclpy(context):
    node = make_node(context)
    declare_parameters(node, DemoConfig)
    try:
        result = node.set_parameters([Parameter('frame', value='odom')])[0]
        assert not result.successful and 'read-only' in result.reason
    finally:
        node.destroy_node()


@pytest.mark.parametrize('value, words', [(-1.0, 'must be in'), ('x', 'must be a number'),
                                          (True, 'must be a number'), (1e308, 'must be in')])
def test_bad_start_up_value_raises_parameter_error(context, value, words):
    node = make_node(context, [Parameter('rate', value=value)])
    try:
        with pytest.raises(ParameterError, match=r"parameter 'rate' " + words):
            declare_parameters(node, DemoConfig)
    finally:
        node.destroy_node()


def test_combination_check_sees_coerced_values(context):
    node = make_node(context)
    values = declare_parameters(node, DemoConfig)

    def build(proposed):
        if proposed['rate'] > proposed['count']:
            raise ValueError(f"rate {proposed['rate']!r} above count")
    add_combination_check(node, values, build)
    try:
        assert not node.set_parameters([Parameter('rate', value=4)])[0].successful
        assert node.set_parameters([Parameter('rate', value=3)])[0].successful
        assert values['rate'] == 3.0
    finally:
        node.destroy_node()


def test_array_values_from_the_parameter_service_are_lists(context):
    """ros2 param set / the SetParameters service deliver arrays as array.array."""
    node = make_node(context)
    values = declare_parameters(node, DemoConfig)
    try:
        box = Parameter.from_parameter_msg(
            Parameter('box', value=[1.0, 1.0, 4.0, 4.0]).to_parameter_msg())
        assert isinstance(box.value, array.array)
        result = node.set_parameters([box])[0]
        assert result.successful, result.reason
        assert values['box'] == [1.0, 1.0, 4.0, 4.0] and isinstance(values['box'], list)
        ints = Parameter.from_parameter_msg(
            Parameter('box', value=[0, 0, 2, 2]).to_parameter_msg())
        assert node.set_parameters([ints])[0].successful
        assert values['box'] == [0.0, 0.0, 2.0, 2.0]
    finally:
        node.destroy_node()


def test_planner_node_refuses_a_range_not_a_type(context):
    """`ros2 param set /robot1/planner grid_resolution -1` ended in rclpy's type error."""
    from region_tracking.nodes.planner_node import PlannerNode
    node = PlannerNode(context=context, namespace='/robot1',
                       parameter_overrides=[Parameter('update_rate', value=2)])
    try:
        assert node.params['update_rate'] == 2.0
        result = node.set_parameters([Parameter('grid_resolution', value=-1)])[0]
        assert not result.successful
        assert 'grid_resolution out of range' in result.reason, result.reason
        assert 'type' not in result.reason
        assert node.set_parameters([Parameter('grid_resolution', value=2)])[0].successful
        assert node.planner.config.grid_resolution == 2.0
        for name, value in (('peer_timeout', 1e308), ('merge_radius', 1e308),
                            ('cost_scale', 1e308), ('regularisation', 1e-300),
                            ('region_sigma', 1e-9), ('comm_range', 1e-9)):
            result = node.set_parameters([Parameter(name, value=value)])[0]
            assert not result.successful and name in result.reason, (name, result.reason)
        described = node.describe_parameter('grid_resolution')
        assert described.floating_point_range[0].to_value == 100.0
    finally:
        node.destroy_node()


@pytest.mark.parametrize('name', ['accel_stddev', 'slip_stddev'])
def test_localizer_refuses_huge_noise_at_run_time(context, name):
    """1e308 passed and overflowed in the EKF's process noise inside a timer."""
    from region_tracking.nodes.localizer_node import LocalizerNode
    node = LocalizerNode(context=context, namespace='/robot1')
    try:
        result = node.set_parameters([Parameter(name, value=1.0e308)])[0]
        assert not result.successful and f'{name} out of range' in result.reason, result.reason
    finally:
        node.destroy_node()


@pytest.mark.parametrize('module, args', [
    ('localizer_node', ['-p', 'accel_stddev:=1.0e308']),
    ('localizer_node', ['-p', 'slip_stddev:=1.0e308']),
    ('planner_node', ['-p', 'grid_resolution:=-1']),
    ('tracker_adapter_node', ['-p', 'bounds:=[0.0, 0.0, 1.0e6, 1.0e6]'])])
def test_bad_start_up_value_exits_2_with_the_reason(ros_env, module, args):
    proc = ros_env.start_module(f'region_tracking.nodes.{module}', '--ros-args', *args)
    assert proc.wait_exit(timeout=60) == 2, proc.output
    assert '[FATAL] parameter' in proc.output or '[FATAL] bounds' in proc.output, proc.output
    assert 'Traceback' not in proc.output


def test_whole_number_in_a_params_file(context, tmp_path):
    """A YAML `2` for a float parameter (config files, launch params_file)."""
    path = tmp_path / 'demo.yaml'
    path.write_text('/**:\n  ros__parameters:\n    rate: 2\n    box: [0, 0, 3, 3]\n',
                    encoding='utf-8')
    node = Node('demo', context=context, cli_args=['--ros-args', '--params-file', str(path)])
    try:
        values = declare_parameters(node, DemoConfig)
        assert values['rate'] == 2.0 and isinstance(values['rate'], float)
        assert values['box'] == [0.0, 0.0, 3.0, 3.0]
        assert node.get_parameter('rate').type_ == Parameter.Type.DOUBLE
    finally:
        node.destroy_node()
