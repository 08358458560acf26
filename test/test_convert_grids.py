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

"""ros/convert.py grids: nav_msgs/OccupancyGrid <-> planner grid cells and OccupancyMap."""

import numpy as np
import pytest
from region_tracking.core.grid import Grid
from region_tracking.ros import convert


def test_grid_message_round_trip_keeps_cells_origin_and_frame():
    grid = Grid(-10.0, 5.0, 10.0, 15.0, 0.5)
    cells = np.zeros(grid.shape, dtype=np.int8)
    cells[3, 7] = 100
    cells[0, 0] = -1
    msg = convert.grid_msg(grid, cells, 'map', convert.stamp(12.5))
    assert (msg.info.width, msg.info.height) == (40, 20)
    assert msg.header.frame_id == 'map' and convert.seconds(msg.header.stamp) == 12.5
    occupancy = convert.occupancy_from_msg(msg)
    assert occupancy.grid == grid
    assert occupancy.occupied.sum() == 1 and occupancy.occupied[3, 7]   # -1 (unknown) = free


@pytest.mark.parametrize('spoil', ['rotated', 'short', 'empty', 'nan'])
def test_unusable_maps_are_refused_with_a_reason(spoil):
    grid = Grid(0.0, 0.0, 4.0, 4.0, 1.0)
    msg = convert.grid_msg(grid, np.zeros(grid.shape, dtype=np.int8), 'map', convert.stamp(0.0))
    if spoil == 'rotated':
        msg.info.origin.orientation.z, msg.info.origin.orientation.w = 0.7071068, 0.7071068
    elif spoil == 'short':
        msg.data = msg.data[:-1]
    elif spoil == 'empty':
        msg.info.width = 0
    else:
        msg.info.origin.position.x = float('nan')
    with pytest.raises(ValueError):
        convert.occupancy_from_msg(msg)
