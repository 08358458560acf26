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

"""docs/parameters.md says what the nodes' parameter tables say."""

from region_tracking.tools.param_reference import DEFAULT_OUT, render


def test_parameter_reference_is_current():
    with open(DEFAULT_OUT, encoding='utf-8') as handle:
        assert handle.read() == render(), (
            'docs/parameters.md is stale: run python -m region_tracking.tools.param_reference')
