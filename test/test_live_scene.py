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

"""The live view's scene builders (tools/live_scene.py), decoded with Foxglove's schemas."""

import base64
import math

from foxglove_ws import decode_sdk_message
import pytest
from region_tracking.core.geometry import Pose2D
from region_tracking.tools import live_scene as ls


def _team() -> ls.TeamView:
    team = ls.TeamView(bounds=(0.0, 0.0, 50.0, 40.0), sensing_range=8.0)
    team.set_pose('robot1', 10.0, 5.0, math.pi / 2)
    team.set_pose('robot1', 10.0, 6.0, math.pi / 2)
    team.robot('robot1').set_goal(20.0, 30.0)
    team.robot('robot1').set_targets([(12.0, 7.0), (float('nan'), 1.0)])
    team.set_pose('robot2', 30.0, 5.0, 0.0)
    team.robot('robot2').set_targets([(12.2, 7.1), (35.0, 9.0)])
    team.set_true_targets([(12.1, 7.0), (35.0, 9.0), (45.0, 30.0)])
    return team


def _entities(team):
    msg = decode_sdk_message(ls.scene_update(team, 5_000_000_000))
    return msg, {e['id']: e for e in msg['entities']}


def test_scene_has_every_part_in_the_map_frame():
    msg, entities = _entities(_team())
    assert msg['deletions'][0]['type'] == 'ALL'
    assert set(entities) == {'world/bounds', 'sim/targets', 'robot/robot1', 'robot/robot2',
                             'targets/robot1', 'targets/robot2', 'goal/robot1', 'path/robot1'}
    assert {e['frame_id'] for e in entities.values()} == {'map'}
    assert entities['robot/robot1']['timestamp'] == '1970-01-01T00:00:05Z'


def test_robot_pose_heading_disc_and_name():
    _, entities = _entities(_team())
    robot = entities['robot/robot1']
    body, disc = robot['cylinders']
    assert body['pose']['position']['x'] == pytest.approx(10.0)
    assert body['pose']['position']['y'] == pytest.approx(6.0)
    assert disc['size']['x'] == pytest.approx(16.0)         # sensing disc: 2 x 8 m
    q = robot['arrows'][0]['pose']['orientation']
    assert 2.0 * math.atan2(q['z'], q['w']) == pytest.approx(math.pi / 2)
    assert robot['texts'][0]['text'] == 'robot1'


def test_reported_targets_coloured_by_robot_and_nan_dropped():
    team = _team()
    _, entities = _entities(team)
    one, two = entities['targets/robot1']['spheres'], entities['targets/robot2']['spheres']
    assert len(one) == 1 and len(two) == 2
    assert one[0]['color']['r'] == pytest.approx(ls.PALETTE[0][0])
    assert two[0]['color']['r'] == pytest.approx(ls.PALETTE[1][0])
    assert len(entities['sim/targets']['spheres']) == 3
    assert team.reported_targets() == 2       # (12, 7) and (12.2, 7.1) are one target


def test_path_spacing_and_length():
    team = ls.TeamView(path_spacing=1.0, path_length=5)
    for i in range(40):
        team.set_pose('r', 0.25 * i, 0.0, 0.0)
    path = list(team.robot('r').path)
    assert len(path) == 5
    assert path[-1][0] == pytest.approx(9.0)
    assert all(b[0] - a[0] == pytest.approx(1.0) for a, b in zip(path, path[1:]))


def test_goal_line_from_robot_to_goal():
    _, entities = _entities(_team())
    points = entities['goal/robot1']['lines'][0]['points']
    assert (points[0]['x'], points[0]['y']) == pytest.approx((10.0, 6.0))
    assert (points[1]['x'], points[1]['y']) == pytest.approx((20.0, 30.0))


def test_frame_transforms_per_robot():
    msg = decode_sdk_message(ls.frame_transforms(_team(), 0))
    frames = {t['child_frame_id']: t for t in msg['transforms']}
    assert set(frames) == {'robot1/base_link', 'robot2/base_link'}
    assert {t['parent_frame_id'] for t in frames.values()} == {'map'}
    assert frames['robot2/base_link']['translation']['x'] == pytest.approx(30.0)


def test_robot_frame_prefix_once():
    assert ls.robot_frame('robot1') == 'robot1/base_link'
    assert ls.robot_frame('/robot1', 'laser') == 'robot1/laser'
    assert ls.robot_frame('robot1', 'robot1/laser') == 'robot1/laser'
    assert ls.robot_frame('robot1', 'other/laser') == 'other/laser'


def _tree(team):
    msg = decode_sdk_message(ls.frame_transforms(team, 7))
    return {t['child_frame_id']: t for t in msg['transforms']}


def test_sensor_frames_hang_under_base_link_without_tf():
    team = _team()
    team.robot('robot1').sensor_frames.add('robot1/laser')
    tree = _tree(team)
    assert tree['robot1/laser']['parent_frame_id'] == 'robot1/base_link'
    assert tree['robot1/laser']['rotation']['w'] == 1.0
    assert tree['robot1/base_link']['parent_frame_id'] == 'map'


def test_team_tf_replaces_the_pose_estimate():
    team = _team()
    team.robot('robot1').sensor_frames.add('robot1/laser')
    team.set_transform('map', 'robot1/odom', (1.0, 2.0, 0.0), (0.0, 0.0, 0.0, 1.0), 3)
    team.set_transform('robot1/odom', 'robot1/base_link', (9.0, 4.0, 0.0), (0, 0, 0, 1), 4)
    team.set_transform('robot1/base_link', 'robot1/laser', (0.2, 0.0, 0.3), (0, 0, 0, 1), 0)
    team.set_transform('map', 'bad', (math.nan, 0.0, 0.0), (0, 0, 0, 1), 0)
    tree = _tree(team)
    assert tree['robot1/base_link']['parent_frame_id'] == 'robot1/odom'
    assert tree['robot1/base_link']['translation']['x'] == 9.0
    assert tree['robot1/laser']['translation']['z'] == pytest.approx(0.3)
    assert tree['robot2/base_link']['parent_frame_id'] == 'map'    # robot2 has no TF
    assert 'bad' not in tree


def test_grid_keeps_size_order_and_clips_unknown():
    cells = bytes([0, 10, 20, 30, 40, 50, 0xFF, 100])       # int8: -1 (unknown) -> 0
    msg = decode_sdk_message(ls.grid_message(4, 2, 0.5, Pose2D(-1.0, 2.0), cells, 'map', 0))
    assert msg['column_count'] == 4 and msg['row_stride'] == 4 and msg['cell_stride'] == 1
    assert msg['cell_size'] == {'x': 0.5, 'y': 0.5}
    assert msg['pose']['position']['x'] == -1.0
    assert list(base64.b64decode(msg['data'])) == [0, 10, 20, 30, 40, 50, 0, 100]
    with pytest.raises(ValueError):
        ls.grid_message(3, 3, 1.0, Pose2D(0.0, 0.0), cells, 'map', 0)


def test_scan_poses_and_fix():
    scan = decode_sdk_message(ls.laser_scan([1.0, 2.0, math.inf], -1.0, 1.0, 'r/base_link', 0))
    assert scan['ranges'][:2] == [1.0, 2.0] and scan['frame_id'] == 'r/base_link'
    poses = decode_sdk_message(ls.poses_in_frame([(1.0, 2.0), (3.0, 4.0, 0.5)], 'map', 0))
    assert [p['position']['x'] for p in poses['poses']] == [1.0, 3.0]
    fix = decode_sdk_message(ls.location_fix(34.0, -118.0, 10.0, [1.0] * 9, 2, 'gps', 0))
    assert fix['latitude'] == 34.0 and fix['position_covariance_type'] == 'DIAGONAL_KNOWN'


def test_observation_record():
    team = _team()
    record = ls.observation_record(team, 12.5, 40.0, 2)
    assert record == {'time': 12.5, 'robots': 2, 'reported_targets': 2, 'observation': 40.0,
                      'observed': 2, 'targets': 3}
    assert ls.observation_record(team, 1.0, None, None)['targets'] is None


def test_empty_team_still_draws_bounds():
    msg = decode_sdk_message(ls.scene_update(ls.TeamView(), 0))
    assert [e['id'] for e in msg['entities']] == ['world/bounds']
    assert decode_sdk_message(ls.frame_transforms(ls.TeamView(), 0))['transforms'] == []


def test_sim_team_live_command_follows_the_sim_params():
    from region_tracking.tools.sim_team import live_command
    args = live_command(['robot1', 'robot2'], '0.0.0.0', 9000,
                        ['world_bounds:=[-10.0, 0.0, 90.0, 60.0]', 'sensing_range:=12'])
    assert args[:2] == ['-m', 'region_tracking.tools.live_view']
    assert args[args.index('--namespaces') + 1:args.index('--host')] == ['robot1', 'robot2']
    assert args[args.index('--bounds') + 1:args.index('--bounds') + 5] == \
        ['-10.0', '0.0', '90.0', '60.0']
    assert args[args.index('--sensing-range') + 1] == '12.0'
    assert args[args.index('--host') + 1] == '0.0.0.0' and '9000' in args
    assert args[-2:] == ['--time', 'stamps']
    default = live_command(['robot1'], '127.0.0.1', 8765)
    assert default[default.index('--bounds') + 1:default.index('--bounds') + 5] == \
        ['0.0', '0.0', '50.0', '50.0']
