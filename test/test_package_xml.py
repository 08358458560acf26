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

"""package.xml is complete for rosdep: every module the package imports has its dependency."""

import ast
import glob
import os
import re
import sys
from xml.etree import ElementTree

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: Python libraries with a rosdep key: import name -> key.
ROSDEP_KEYS = {'numpy': 'python3-numpy', 'scipy': 'python3-scipy', 'serial': 'python3-serial',
               'can': 'python3-can', 'yaml': 'python3-yaml',
               'matplotlib': 'python3-matplotlib', 'tqdm': 'python3-tqdm'}
#: Python libraries without a rosdep key: import name -> distribution in requirements-ros.txt.
PIP_ONLY = {'filterpy': 'filterpy', 'pymap3d': 'pymap3d', 'rosbags': 'rosbags',
            'foxglove': 'foxglove-sdk', 'dask': 'dask', 'distributed': 'distributed',
            'transforms3d': 'transforms3d'}


def imported_modules() -> dict[str, str]:
    """Return {top-level module: a file importing it} over the package and launch files."""
    found: dict[str, str] = {}
    paths = glob.glob(os.path.join(ROOT, 'region_tracking', '**', '*.py'), recursive=True)
    paths += glob.glob(os.path.join(ROOT, 'launch', '*.py'))
    for path in paths:
        tree = ast.parse(open(path, encoding='utf-8').read(), path)
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                found.setdefault(name.split('.')[0], os.path.relpath(path, ROOT))
    return found


def package_xml_depends() -> set[str]:
    root = ElementTree.parse(os.path.join(ROOT, 'package.xml')).getroot()
    return {e.text.strip() for tag in ('exec_depend', 'depend') for e in root.iter(tag)}


def requirements() -> set[str]:
    names = set()
    for line in open(os.path.join(ROOT, 'requirements-ros.txt'), encoding='utf-8'):
        match = re.match(r'\s*([A-Za-z0-9_.-]+)', line)
        if match and not line.lstrip().startswith(('#', '-')):
            names.add(match.group(1).lower())
    return names


def test_every_import_has_its_dependency():
    depends, pip = package_xml_depends(), requirements()
    missing = []
    for module, where in sorted(imported_modules().items()):
        if module in sys.stdlib_module_names or module == 'region_tracking':
            continue
        if module in PIP_ONLY:
            if PIP_ONLY[module] not in pip:
                missing.append(f'{module} ({where}): {PIP_ONLY[module]} in requirements-ros.txt')
        elif ROSDEP_KEYS.get(module, module) not in depends:
            missing.append(f'{module} ({where}): <exec_depend>{ROSDEP_KEYS.get(module, module)}')
    assert not missing, 'package.xml / requirements-ros.txt lack:\n' + '\n'.join(missing)


def test_no_dependency_is_left_over():
    used = {ROSDEP_KEYS.get(m, m) for m in imported_modules()}
    assert package_xml_depends() - used == set()
