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
Move multi-line docstring summaries to the second line (ament_pep257 rule D213).

    python scripts/fix_docstrings.py FILE...
"""

import re
import sys

PATTERN = re.compile(r'^(?P<indent>[ \t]*)(?P<prefix>[rb]?)"""(?P<first>[^"\n]+)\n', re.M)


def fix(text: str) -> str:
    """Return text with every multi-line docstring opening on its own line."""
    def repl(match):
        indent, first = match.group('indent'), match.group('first')
        if first.rstrip().endswith('"""'):
            return match.group(0)
        return f'{indent}{match.group("prefix")}"""\n{indent}{first}\n'
    return PATTERN.sub(repl, text)


if __name__ == '__main__':
    for path in sys.argv[1:]:
        with open(path, encoding='utf-8') as handle:
            old = handle.read()
        new = fix(old)
        if new != old:
            with open(path, 'w', encoding='utf-8') as handle:
                handle.write(new)
            print(f'fixed {path}')
