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
The live view end to end: a Foxglove WebSocket client against `sim_team --live`.

A short run (2 robots, 6 targets, 30 sim s at 3x) with the live view on a free port; the
client (test/foxglove_ws.py) checks the advertised channels and their schemas, subscribes to
all of them and decodes real messages: both robots drawn inside the world, the TF of both,
an urgency grid of the planner's size, the Observation series. A second, stand-alone
`live_view` without --namespaces beside the same team must find both robots in the graph.
"""

import base64
import json
import socket

from foxglove_ws import LiveClient
import pytest
from region_tracking.tools.live_view import channel_topics
from view_configs import layout_names, rviz_names

pytestmark = pytest.mark.ros

WORLD = (0.0, 0.0, 50.0, 50.0)      # sim_team's world; the planner's grid is 1 m
NAMES = ['robot1', 'robot2']


def free_port() -> int:
    """Return a TCP port that was free a moment ago."""
    with socket.socket() as sock:
        sock.bind(('127.0.0.1', 0))
        return sock.getsockname()[1]


def inside(x, y, margin=0.5):
    """Return True if (x, y) lies in the world (with a margin)."""
    return WORLD[0] - margin <= x <= WORLD[2] + margin and \
        WORLD[1] - margin <= y <= WORLD[3] + margin


def under_map(frame, parents):
    """Return True if frame's chain of parents (child -> parent) ends in map."""
    for _ in range(10):
        if frame == 'map':
            return True
        frame = parents.get(frame)
    return False


def robot_entities(client):
    """Return {name: entity} of the robots drawn in the latest scene."""
    scenes = client.messages.get('/live/scene', [])
    if not scenes:
        return {}
    return {e['id'].split('/', 1)[1]: e for e in scenes[-1]['entities']
            if e['id'].startswith('robot/')}


def test_sim_team_live(ros_env, tmp_path):
    port = free_port()
    team = ros_env.start_module(
        'region_tracking.tools.sim_team', '--robots', '2', '--targets', '6', '--duration',
        '900', '--real-time-factor', '3', '--seed', '2', '--no-record', '--output',
        str(tmp_path / 'run'), '--live', '--port', str(port), name='sim_team')
    url = team.wait_for(r'live view on (ws://\S+)', timeout=120).group(1)
    assert url == f'ws://127.0.0.1:{port}'
    client = LiveClient(url)
    try:
        expected = channel_topics(NAMES)
        assert client.wait_for(lambda c: set(expected) <= set(c.topics()), timeout=30), \
            sorted(client.topics())
        topics = client.topics()
        for topic, schema in expected.items():
            assert topics[topic]['schemaName'] == schema, topic
            encoding = 'json' if schema == 'region_tracking.Observation' else 'protobuf'
            assert topics[topic]['encoding'] == encoding, topic
        assert 'time' in client.server_info['capabilities']

        def ready(c):
            grids = c.messages.get('/robot1/planner/urgency', [])
            records = c.messages.get('/live/observation', [])
            tfs = c.messages.get('/live/tf', [])
            return (set(robot_entities(c)) == set(NAMES) and grids and tfs
                    and all(under_map(f'{n}/base_link',
                                      {t['child_frame_id']: t['parent_frame_id']
                                       for t in tfs[-1]['transforms']}) for n in NAMES)
                    and records
                    and records[-1]['robots'] == 2 and records[-1]['observation'] is not None
                    and c.messages.get('/robot2/scan') and c.messages.get('/robot1/goal_pose'))

        assert client.wait_for(ready, timeout=120, subscribe=lambda c: list(expected)), \
            {t: len(m) for t, m in client.messages.items()}
        for name, entity in robot_entities(client).items():
            position = entity['cylinders'][0]['pose']['position']
            assert inside(position['x'], position['y']), (name, position)
            assert entity['texts'][0]['text'] == name
        frames = {t['child_frame_id']: t for t in client.messages['/live/tf'][-1]['transforms']}
        parents = {child: t['parent_frame_id'] for child, t in frames.items()}
        for name in NAMES:
            assert under_map(f'{name}/base_link', parents), parents
        if 'robot1/odom' not in frames:      # no tf2_msgs: placed from the pose estimates
            for name in NAMES:
                position = frames[f'{name}/base_link']['translation']
                assert inside(position['x'], position['y'])
        grid = client.messages['/robot1/planner/urgency'][-1]
        assert grid['frame_id'] == 'map' and grid['cell_size'] == {'x': 1.0, 'y': 1.0}
        assert grid['column_count'] == 50
        cells = base64.b64decode(grid['data'])
        assert len(cells) == 50 * grid['row_stride'] and max(cells) <= 100
        record = client.messages['/live/observation'][-1]
        assert record['targets'] == 6 and 0.0 <= record['observation'] <= 100.0
        scan = client.messages['/robot2/scan'][-1]
        assert scan['frame_id'].startswith('robot2/') and len(scan['ranges']) > 0
        assert under_map(scan['frame_id'], parents), (scan['frame_id'], parents)

        # The RViz config's topics of these robots (and the sim's) are in the team's graph;
        # the layout's are channels this live view serves, its frames map or a served TF.
        rviz_topics, _ = rviz_names()
        mine = {t for t in rviz_topics if t.split('/')[1] in NAMES + ['sim']}

        def topics_of(lines):
            return {line.split()[0] for line in lines if line.startswith('/')}

        graph = ros_env.list_graph([], lambda lines: mine <= topics_of(lines), timeout=30)
        in_graph = topics_of(graph)
        assert mine and mine <= in_graph, sorted(mine - in_graph)
        layout_topics, layout_frames = layout_names()
        mine = {t for t in layout_topics if t.split('/')[1] in NAMES + ['live', 'sim']}
        assert mine <= set(client.topics()), sorted(mine - set(client.topics()))
        assert layout_frames <= {'map'} | set(frames)
        assert client.messages['/robot1/goal_pose'][-1]['frame_id'] == 'map'

        # A stand-alone live view beside the running team finds its robots in the graph.
        other_port = free_port()
        other = ros_env.start_module('region_tracking.tools.live_view', '--port',
                                     str(other_port), '--ros-args', '-p', 'use_sim_time:=true',
                                     name='live_view')
        other.wait_for(r'serving on ws://127\.0\.0\.1:' + str(other_port), timeout=60)
        second = LiveClient(f'ws://127.0.0.1:{other_port}')
        try:
            assert second.wait_for(lambda c: set(expected) <= set(c.topics()), timeout=60), \
                sorted(second.topics())
        finally:
            second.close()
        assert other.stop() == 0, other.output[-3000:]
    finally:
        client.close()
    # The run is long enough to outlast every check above; Ctrl-C ends it with its result.
    assert team.alive(), team.output[-5000:]
    assert team.stop(grace=60) == 0, team.output[-5000:]
    assert 'sim_team: interrupted' in team.output, team.output[-5000:]
    result = json.loads(next(ln for ln in team.lines if ln.startswith('result: '))[8:])
    assert result['live'] == url and result['lost'] == []
