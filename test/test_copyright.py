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

"""Every Python file carries the Apache-2.0 license header (ament_copyright's job)."""

import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SKIP = {'.venv', 'build', 'install', 'log', '.git', '.pytest_cache', '.hypothesis', 'output'}


def python_files():
    """Yield every .py file of the repository outside build and venv folders."""
    for folder, dirs, files in os.walk(ROOT):
        dirs[:] = sorted(d for d in dirs if d not in SKIP and not d.endswith('.egg-info'))
        for name in sorted(files):
            if name.endswith('.py'):
                yield os.path.relpath(os.path.join(folder, name), ROOT)


@pytest.mark.linter
@pytest.mark.copyright
def test_license_headers():
    missing = []
    for path in python_files():
        with open(os.path.join(ROOT, path), encoding='utf-8') as handle:
            head = handle.read(1200)
        if not (head.startswith('# Copyright ') and
                'Licensed under the Apache License, Version 2.0' in head):
            missing.append(path)
    assert not missing, 'files without the Apache-2.0 header: ' + ', '.join(missing)
