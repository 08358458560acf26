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
Every key of config/<executable>.yaml is a parameter its node declares (no silent typos).

The files are generated from the declarations (keys, order, comments) and every value
passes its parameter's check and its config's cross-field rules.
"""

import importlib
import os

import pytest
from region_tracking.core import node_configs
from region_tracking.core.params import check
from region_tracking.core.planner import PlannerConfig
from region_tracking.core.vfh import VfhParams
from region_tracking.nodes import robot
from region_tracking.ros.parameters import config_from
from region_tracking.sim.node_config import SimWorldNodeConfig
from region_tracking.tools.param_reference import config_path, NODES, render_yaml
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.mark.parametrize('exe, module_name', NODES)
def test_config_keys_are_declared(exe, module_name):
    path = os.path.join(ROOT, 'config', exe + '.yaml')
    if not os.path.exists(path):
        pytest.skip(f'{exe} has no config file')
    with open(path, encoding='utf-8') as handle:
        data = yaml.safe_load(handle)
    declared = {p.name for p in importlib.import_module(module_name).PARAMS} | {'use_sim_time'}
    for key, section in data.items():
        unknown = set(section.get('ros__parameters', {})) - declared
        assert not unknown, f'{path} [{key}]: undeclared parameters {sorted(unknown)}'


CONFIGS = {'localizer': node_configs.LocalizerConfig,
           'tracker_adapter': node_configs.TrackerAdapterConfig,
           'rmp_driver': node_configs.RmpDriverConfig,
           'sim_world': SimWorldNodeConfig, 'robot': robot.RobotConfig}


@pytest.mark.parametrize('exe, module_name', NODES)
def test_config_file_is_generated_from_the_declarations(exe, module_name):
    """Every declared parameter is in the file, in order, with its generated comment."""
    path = config_path(exe)
    with open(path, encoding='utf-8') as handle:
        text = handle.read()
    assert text == render_yaml(exe, module_name, text), (
        f'{path} is stale: run python -m region_tracking.tools.param_reference --yaml')


@pytest.mark.parametrize('exe, module_name', NODES)
def test_config_values_pass_their_checks(exe, module_name):
    with open(config_path(exe), encoding='utf-8') as handle:
        values = yaml.safe_load(handle)['/**']['ros__parameters']
    for spec in importlib.import_module(module_name).PARAMS:
        reason = check(spec, values[spec.name])
        assert reason is None, f'config/{exe}.yaml: {spec.name} {reason}'
    if exe == 'planner':
        config_from(PlannerConfig, {**values, 'bounds': tuple(values['bounds'])}).validate()
    elif exe == 'navigator':
        config_from(VfhParams, values)
    elif exe in CONFIGS:
        config_from(CONFIGS[exe], values).validate()
