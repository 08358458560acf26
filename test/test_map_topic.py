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

"""The map over DDS: sim_world publishes its obstacles on /map, a planner plans around them."""

import pytest

pytestmark = pytest.mark.ros

SIM = 'region_tracking.nodes.sim_world_node'
PLANNER = 'region_tracking.nodes.planner_node'


def test_sim_world_map_reaches_a_late_planner_and_is_well_formed(ros_env):
    sim = ros_env.start_module(
        SIM, '--ros-args', '--params-file', 'config/sim_world.yaml',
        '-p', 'robot_names:=[robot1]', '-p', 'robot_poses:=[5.0,5.0,0.0]',
        '-p', 'obstacle_rectangles:=[20.0,10.0,30.0,40.0]', '-p', 'map_resolution:=0.5',
        '-p', 'imu_rate:=5.0', '-p', 'scan_rate:=1.0')
    sim.wait_for(r'sim_world: 1 robots', timeout=90)
    # started after the map was published: transient local delivers it all the same
    planner = ros_env.start_module(
        PLANNER, '--ros-args', '--params-file', 'config/planner.yaml',
        '-r', '__ns:=/robot1', '-r', 'map:=/map')
    line = planner.wait_for(r'map (\d+) x (\d+) at 0\.5 m: planning around (\d+) occupied',
                            timeout=90)
    width, height, occupied = (int(v) for v in line.groups())
    assert (width, height) == (100, 100)
    # the 10 x 30 m box (and the half cell around its edges) at 0.5 m cells
    assert 20 * 60 <= occupied <= 22 * 62
