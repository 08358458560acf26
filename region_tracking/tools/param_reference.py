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
Write the parameter reference (docs/parameters.md) and config/<node>.yaml from the declarations.

    python -m region_tracking.tools.param_reference [--check] [--out docs/parameters.md]
    python -m region_tracking.tools.param_reference --yaml [--check]

Every parameter is declared once, as a ``param(...)`` field of a config dataclass
(region_tracking.core.params); each node module's PARAMS is the list of its ParamSpecs. This
renders them, so neither the reference nor the config files can drift from the code
(test/test_param_reference.py and test/test_config_files.py check). A config file keeps its
own header comment and values (a value may differ from the default); its keys, their order
and their comments are generated.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import textwrap
from typing import Optional

from region_tracking.core.params import ParamSpec
import yaml

NODES = [
    ('localizer', 'region_tracking.nodes.localizer_node'),
    ('tracker_adapter', 'region_tracking.nodes.tracker_adapter_node'),
    ('planner', 'region_tracking.nodes.planner_node'),
    ('navigator', 'region_tracking.nodes.navigator_node'),
    ('rmp_driver', 'region_tracking.nodes.rmp_driver_node'),
    ('sim_world', 'region_tracking.nodes.sim_world_node'),
    ('robot', 'region_tracking.nodes.robot'),
    ('team_link', 'region_tracking.nodes.team_link_node'),
]
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_OUT = os.path.join(ROOT, 'docs', 'parameters.md')
CONFIG_DIR = os.path.join(ROOT, 'config')


def node_specs(module_name: str) -> list[ParamSpec]:
    """Return the ParamSpecs a node module declares (its PARAMS)."""
    from region_tracking.ros.parameters import param_specs
    return param_specs(importlib.import_module(module_name).PARAMS)


def _cell(text: str) -> str:
    return text.replace('|', '\\|').replace('\n', ' ')


def strategy_table() -> list[str]:
    """Return the Markdown table of the planner's strategies, from the registry."""
    from region_tracking.core import strategy as registry
    lines = ['## Planner strategies', '',
             'The values of the planner parameter `strategy` (the registry in',
             "`region_tracking/core/strategy/`); each strategy's own parameters are planner",
             'parameters below.', '',
             '| strategy | label | communication | summary | its parameters |',
             '|---|---|---|---|---|']
    for name, cls in registry.REGISTRY.items():
        own = ', '.join(f'`{flat}`' for flat, _, _ in cls.flat_fields()) or '-'
        lines.append(f'| `{name}` | {_cell(cls.label or name)} | '
                     f'{"yes" if cls.communicates else "none"} | {_cell(cls.summary)} | '
                     f'{own} |')
    return lines


def render() -> str:
    """Return the Markdown reference of every node's parameters."""
    lines = ['# Parameter reference', '',
             'Generated from the parameter declarations (`param(...)` fields of the core config',
             'dataclasses) by `python -m region_tracking.tools.param_reference`; do not edit by',
             'hand. Every parameter is declared with this description, unit and range (shown by',
             '`ros2 param describe`), validated at start-up (a bad value stops the node with exit',
             'code 2 and the reason) and at run time (refused with the reason). Whole numbers',
             'are accepted for float parameters. Defaults are in `config/<executable>.yaml` too.',
             '']
    lines += strategy_table() + ['']
    for exe, module_name in NODES:
        lines += [f'## {exe}', '', '| parameter | default | unit | range | description |',
                  '|---|---|---|---|---|']
        for spec in node_specs(module_name):
            flag = ' (read-only)' if spec.read_only else ''
            rule = spec.range_text()
            if spec.length is not None:
                rule = f'{spec.length} values' + (f', each {rule}' if rule else '')
            lines.append(f'| `{spec.name}` | `{_cell(repr(spec.default))}` | {_cell(spec.unit)} '
                         f'| {_cell(rule)} | {_cell(spec.description)}{flag} |')
        lines.append('')
    return '\n'.join(lines)


def _yaml_value(value) -> str:
    text = yaml.safe_dump(value, default_flow_style=True, width=1000).strip()
    return text[:-len('\n...')].strip() if text.endswith('\n...') else text


def _comment(spec: ParamSpec) -> list[str]:
    text = spec.description
    extras = [spec.unit] if spec.unit else []
    rule = spec.range_text()
    if rule:
        extras.append(rule if spec.choices is not None else 'range ' + rule)
    if spec.length is not None:
        extras.append(f'{spec.length} values')
    if spec.read_only:
        extras.append('read-only')
    if extras:
        text += ' (' + ', '.join(extras) + ')'
    return textwrap.wrap(text, width=91, initial_indent='    # ', subsequent_indent='    #   ')


def render_yaml(exe: str, module_name: str, current: Optional[str] = None) -> str:
    """
    Return config/<exe>.yaml: current's header and values, keys and comments from the specs.

    current is the file's present text (None: no header, default values).
    """
    header: list[str] = []
    values: dict = {}
    if current:
        for line in current.splitlines():
            if not line.startswith('#'):
                break
            header.append(line)
        data = yaml.safe_load(current) or {}
        values = (data.get('/**') or {}).get('ros__parameters') or {}
    lines = header + ['/**:', '  ros__parameters:']
    for spec in node_specs(module_name):
        lines += _comment(spec)
        lines.append(f'    {spec.name}: {_yaml_value(values.get(spec.name, spec.default))}')
    return '\n'.join(lines) + '\n'


def config_path(exe: str) -> str:
    """Return the path of config/<exe>.yaml."""
    return os.path.join(CONFIG_DIR, exe + '.yaml')


def _read(path: str) -> Optional[str]:
    try:
        with open(path, encoding='utf-8') as handle:
            return handle.read()
    except FileNotFoundError:
        return None


def main(argv: list | None = None) -> int:
    """Write (or with --check, verify) the reference file, or with --yaml the config files."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--out', default=DEFAULT_OUT)
    parser.add_argument('--yaml', action='store_true',
                        help='the config/<executable>.yaml files instead of the reference')
    parser.add_argument('--check', action='store_true',
                        help='exit 1 if a file differs from what the code says')
    args = parser.parse_args(argv)
    if args.yaml:
        targets = []
        for exe, module_name in NODES:
            path = config_path(exe)
            targets.append((path, render_yaml(exe, module_name, _read(path))))
    else:
        targets = [(args.out, render())]
    stale = [path for path, text in targets if _read(path) != text]
    if args.check:
        for path in stale:
            print(f'{path} is out of date: run python -m region_tracking.tools.param_reference'
                  + (' --yaml' if args.yaml else ''), file=sys.stderr)
        return 1 if stale else 0
    for path, text in targets:
        if path in stale:
            with open(path, 'w', encoding='utf-8') as handle:
                handle.write(text)
            print(f'wrote {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
