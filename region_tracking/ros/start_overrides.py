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
The one use of a private rclpy attribute in the package: a node's start-up overrides.

A user writes ``-p rate:=2`` or a YAML ``rate: 2`` for a float parameter. rclpy applies an
override as it is at declaration (its pre-set callbacks do not run there), so the integer
would be refused as the wrong type and the node would not start. rclpy has no public way to
read the overrides before declaring, so :func:`start_up_overrides` reads
``Node._parameter_overrides`` (rclpy Jazzy: a ``{name: Parameter}`` dict set in
``Node.__init__`` from the command line, the params files and ``parameter_overrides=``), and
the declaration then passes the coerced value with ``ignore_override=True``.

test/test_start_overrides.py is the contract test: it fails with :data:`CONTRACT` if rclpy
renames the attribute or changes what it holds. Run-time changes need none of this (a
public pre-set callback turns whole numbers into floats).
"""

from __future__ import annotations

from typing import Any

from rclpy.node import Node
from rclpy.parameter import Parameter

#: The private attribute read, and what it must be.
ATTRIBUTE = '_parameter_overrides'
CONTRACT = (f'rclpy.node.Node.{ATTRIBUTE} is no longer a dict of rclpy.parameter.Parameter '
            'by name: region_tracking/ros/start_overrides.py needs a new way to read a '
            "node's start-up parameter overrides (whole numbers for float parameters)")


class OverridesContractError(RuntimeError):
    """rclpy no longer keeps the start-up overrides where this module reads them."""


def start_up_overrides(node: Node) -> dict[str, Any]:
    """Return node's start-up parameter overrides as {name: value}; raise if rclpy changed."""
    overrides = getattr(node, ATTRIBUTE, None)
    if not isinstance(overrides, dict) or not all(
            isinstance(name, str) and isinstance(p, Parameter) for name, p in overrides.items()):
        raise OverridesContractError(CONTRACT)
    return {name: parameter.value for name, parameter in overrides.items()}
