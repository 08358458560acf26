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


"""
Contract test of the package's one private rclpy use (ros/start_overrides.py).

If rclpy renames ``Node._parameter_overrides`` or changes what it holds, these tests fail with
the module's CONTRACT message, which says what to change.
"""

import pytest
import rclpy
from rclpy.parameter import Parameter

from region_tracking.ros.start_overrides import (ATTRIBUTE, CONTRACT, OverridesContractError,
                                                 start_up_overrides)


@pytest.fixture
def context():
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=201)
    yield ctx
    rclpy.try_shutdown(context=ctx)


def _node(context, *args: str, **kwargs):
    return rclpy.create_node('overrides_probe', context=context, start_parameter_services=False,
                             cli_args=['--ros-args', *args], **kwargs)


def test_rclpy_keeps_command_line_and_keyword_overrides_where_we_read_them(context):
    node = _node(context, '-p', 'rate:=2', '-p', 'gains:=[1, 2]',
                 parameter_overrides=[Parameter('name', value='x')])
    try:
        assert isinstance(getattr(node, ATTRIBUTE, None), dict), CONTRACT
        overrides = start_up_overrides(node)
        assert overrides == {'rate': 2, 'gains': [1, 2], 'name': 'x'}, CONTRACT
        assert type(overrides['rate']) is int, CONTRACT   # the whole number as given
    finally:
        node.destroy_node()


def test_rclpy_keeps_params_file_overrides_where_we_read_them(context, tmp_path):
    path = tmp_path / 'p.yaml'
    path.write_text('/**:\n  ros__parameters:\n    rate: 3\n')
    node = _node(context, '--params-file', str(path))
    try:
        assert start_up_overrides(node) == {'rate': 3}, CONTRACT
    finally:
        node.destroy_node()


def test_a_changed_attribute_fails_loudly():
    class Changed:
        _parameter_overrides = [('rate', 2)]
    with pytest.raises(OverridesContractError, match='start_overrides.py'):
        start_up_overrides(Changed())
