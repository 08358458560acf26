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

"""Every key of config/<executable>.yaml is a parameter its node declares (no silent typos)."""

import importlib
import os

import pytest
from region_tracking.tools.param_reference import NODES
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
