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

"""Per-peer bookkeeping stays bounded: throttled-warning kinds named after peers."""

from region_tracking.ros.throttle import ThrottledWarnings


def test_throttled_warning_kinds_do_not_grow_without_bound():
    class Logger:
        def warning(self, text):
            pass

    warn = ThrottledWarnings(Logger(), period=0.0)
    for i in range(5000):
        warn(f'dropped team/pose of /peer_{chr(97 + i % 26)}{i:x}: frame', key=f'peer {i}')
    assert len(warn._last) <= 1000
