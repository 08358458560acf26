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

"""The topics and frames that the shipped RViz config and Foxglove layout name."""

from __future__ import annotations

import json
import os

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RVIZ = os.path.join(ROOT, 'rviz', 'team.rviz')
LAYOUT = os.path.join(ROOT, 'foxglove', 'team_layout.json')
_FRAME_KEYS = ('Fixed Frame', 'Reference Frame', 'Target Frame', 'Frame')


def _walk(node):
    if isinstance(node, dict):
        yield node
        for value in node.values():
            yield from _walk(value)
    elif isinstance(node, list):
        for value in node:
            yield from _walk(value)


def rviz_names(path: str = RVIZ) -> tuple[set[str], set[str]]:
    """Return (topics, frames) named in an RViz 2 config (every display, nested groups too)."""
    with open(path, encoding='utf-8') as handle:
        config = yaml.safe_load(handle)
    topics, frames = set(), set()
    for node in _walk(config):
        for key, value in node.items():
            if key.endswith('Topic') and value not in (None, ''):
                topics.add(value['Value'] if isinstance(value, dict) else value)
            elif key in _FRAME_KEYS and isinstance(value, str) and value != '<Fixed Frame>':
                frames.add(value)
    return topics, frames


def layout_names(path: str = LAYOUT) -> tuple[set[str], set[str]]:
    """Return (topics, frames) named in a Foxglove layout (3D, Plot, Raw Messages, Map)."""
    with open(path, encoding='utf-8') as handle:
        layout = json.load(handle)
    topics, frames = set(), set()
    for panel_id, config in layout['configById'].items():
        kind = panel_id.split('!', 1)[0]
        if kind == '3D':
            topics |= set(config.get('topics', {}))
            frames |= {config['followTf']} if config.get('followTf') else set()
            frames |= {layer['frameId'] for layer in config.get('layers', {}).values()
                       if layer.get('frameId')}
            publish = config.get('publish', {})
            topics |= {publish[k] for k in ('poseTopic', 'pointTopic', 'poseEstimateTopic')
                       if publish.get(k)}
        elif kind == 'Plot':
            topics |= {path['value'].split('.', 1)[0] for path in config['paths']}
        elif kind == 'RawMessages':
            topics |= {config['topicPath'].split('.', 1)[0]}
        elif kind == 'map':
            topics |= {config['followTopic']} if config.get('followTopic') else set()
            topics |= set(config.get('disabledTopics', []))
        else:
            raise AssertionError(f'unchecked panel {panel_id}')
    return topics, frames
