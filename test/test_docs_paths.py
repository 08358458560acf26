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

"""The docs name only files and modules that exist (paths and dotted module names)."""

import glob
import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = sorted(glob.glob(os.path.join(ROOT, 'docs', '*.md'))) + [
    os.path.join(ROOT, 'README.md'), os.path.join(ROOT, 'CONTRIBUTING.md')]
#: region_tracking/<...>.py, benchmarks/<...>.py, test/<...>.py, config/<...>.yaml, launch/...
PATH = re.compile(r'(?<![\w/.])((?:region_tracking|benchmarks|test|config|launch|scripts|docs)'
                  r'/[\w/.*<>{},-]*[\w*>/}])')
#: region_tracking.a.b (a module, maybe followed by an attribute)
MODULE = re.compile(r'(?<![\w/.])(region_tracking(?:\.\w+)+)')
#: short forms the docs use: nodes/x.py, runtime/x.py, core/x.py ... inside the package
SHORT = re.compile(r'(?<![\w/.])((?:core|sim|nodes|ros|runtime|drivers|experiments|tools)'
                   r'/[\w/]+\.py)')


def _expand(path: str) -> list[str]:
    """Expand one {a,b,...} of a path (a shell brace list), recursively."""
    match = re.search(r'\{([^{}]*)\}', path)
    if not match:
        return [path]
    return [expanded for choice in match.group(1).split(',')
            for expanded in _expand(path[:match.start()] + choice + path[match.end():])]


def _module_exists(dotted: str) -> bool:
    parts = dotted.split('.')
    for end in range(len(parts), 1, -1):       # the longest prefix that is a module
        base = os.path.join(ROOT, *parts[:end])
        if os.path.isfile(base + '.py') or os.path.isfile(os.path.join(base, '__init__.py')):
            return True
    return False


def test_every_named_path_and_module_exists():
    missing = []
    for doc in DOCS:
        text = open(doc, encoding='utf-8').read()
        name = os.path.relpath(doc, ROOT)
        for path in set(PATH.findall(text)):
            pattern = re.sub(r'<\w+>', '*', path)     # a placeholder: bench_<area>.py
            if not all(glob.glob(os.path.join(ROOT, p)) for p in _expand(pattern)):
                missing.append(f'{name}: {path}')
        for path in set(SHORT.findall(text)):
            if not os.path.exists(os.path.join(ROOT, 'region_tracking', path)):
                missing.append(f'{name}: {path}')
        for dotted in set(MODULE.findall(text)):
            if not _module_exists(dotted):
                missing.append(f'{name}: {dotted}')
    assert not missing, 'the docs name what does not exist:\n' + '\n'.join(sorted(missing))


def test_the_runtime_page_is_a_reference_not_a_notebook():
    with open(os.path.join(ROOT, 'docs', 'runtime.md'), encoding='utf-8') as page:
        assert len(page.read().splitlines()) <= 200
