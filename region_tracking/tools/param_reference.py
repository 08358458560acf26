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
Write the parameter reference of every node (docs/parameters.md) from the nodes' own tables.

    python -m region_tracking.tools.param_reference [--check] [--out docs/parameters.md]

Each node module lists its parameters as nodes.common.Param entries in PARAMS; this renders
them, so the reference can never drift from the code (test/test_param_reference.py checks).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

NODES = [
    ('localizer', 'region_tracking.nodes.localizer_node'),
    ('tracker_adapter', 'region_tracking.nodes.tracker_adapter_node'),
    ('planner', 'region_tracking.nodes.planner_node'),
    ('navigator', 'region_tracking.nodes.navigator_node'),
    ('rmp_driver', 'region_tracking.nodes.rmp_driver_node'),
    ('sim_world', 'region_tracking.nodes.sim_world_node'),
    ('robot', 'region_tracking.nodes.robot'),
]
DEFAULT_OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), 'docs', 'parameters.md')


def _cell(text: str) -> str:
    return text.replace('|', '\\|').replace('\n', ' ')


def render() -> str:
    """Return the Markdown reference of every node's parameters."""
    lines = ['# Parameter reference', '',
             "Generated from the nodes' own parameter tables by",
             '`python -m region_tracking.tools.param_reference`; do not edit by hand.',
             'Every parameter is declared with this description, validated at start-up (a bad',
             'value stops the node with exit code 2 and the reason) and at run time (refused',
             'with the reason). Defaults are in `config/<executable>.yaml` too.', '']
    for exe, module_name in NODES:
        module = importlib.import_module(module_name)
        lines += [f'## {exe}', '', '| parameter | default | description |', '|---|---|---|']
        for param in module.PARAMS:
            flag = ' (read-only)' if param.read_only else ''
            lines.append(f'| `{param.name}` | `{_cell(repr(param.default))}` | '
                         f'{_cell(param.description)}{flag} |')
        lines.append('')
    return '\n'.join(lines)


def main(argv: list | None = None) -> int:
    """Write (or with --check, verify) the reference file."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--out', default=DEFAULT_OUT)
    parser.add_argument('--check', action='store_true',
                        help='exit 1 if the file differs from what the code says')
    args = parser.parse_args(argv)
    text = render()
    if args.check:
        try:
            with open(args.out, encoding='utf-8') as handle:
                current = handle.read()
        except FileNotFoundError:
            current = ''
        if current != text:
            print(f'{args.out} is out of date: run python -m '
                  'region_tracking.tools.param_reference', file=sys.stderr)
            return 1
        return 0
    with open(args.out, 'w', encoding='utf-8') as handle:
        handle.write(text)
    print(f'wrote {args.out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
