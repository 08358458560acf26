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
Run every benchmark under benchmarks/ and write one JSON file and one readable table.

A benchmark is a module benchmarks/bench_<topic>.py with a function `run() -> list[dict]`;
each dict is one measurement: {'name': str, 'value': float, 'unit': str} plus optional
'goal' (text such as '< 1 ms'), 'met' (bool) and 'note'. Results go to
benchmarks/results/suite.json and benchmarks/results/suite.md (or --out-dir), beside the
logs of the longer benchmarks and investigations (benchmarks/investigations/).

    python benchmarks/run_all.py [--only planner] [--out-dir DIR]
"""

import argparse
import datetime
import glob
import importlib.util
import json
import os
import platform
import sys
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))


def load(path):
    """Import a benchmark module from its file path."""
    name = os.path.splitext(os.path.basename(path))[0]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def table(results):
    """Render results as a Markdown table."""
    lines = ['| benchmark | measurement | value | unit | goal | met |',
             '|---|---|---|---|---|---|']
    for bench, rows in results.items():
        for row in rows:
            met = row.get('met')
            lines.append('| {} | {} | {} | {} | {} | {} |'.format(
                bench, row['name'], _fmt(row.get('value')), row.get('unit', ''),
                row.get('goal', ''), '' if met is None else ('yes' if met else 'NO')))
    return '\n'.join(lines)


def _fmt(value):
    if isinstance(value, float):
        return f'{value:.4g}'
    return str(value)


def main(argv=None):
    """Run the selected benchmarks; exit non-zero if one raised."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--only', action='append', default=[],
                        help='run only bench_<ONLY>.py (repeatable)')
    parser.add_argument('--out-dir', default=os.path.join(HERE, 'results'))
    args = parser.parse_args(argv)
    sys.path.insert(0, os.path.dirname(HERE))
    sys.path.insert(0, HERE)
    paths = sorted(glob.glob(os.path.join(HERE, 'bench_*.py')))
    if args.only:
        paths = [p for p in paths if os.path.basename(p)[6:-3] in args.only]
    from bench_machine import reference
    machine_before = reference()
    results, failed = {}, []
    for path in paths:
        bench = os.path.basename(path)[6:-3]
        print(f'== {bench}', flush=True)
        start = time.perf_counter()
        try:
            rows = load(path).run()
        except Exception:  # noqa: B902 - report every failing benchmark, then go on
            traceback.print_exc()
            failed.append(bench)
            continue
        results[bench] = rows
        for row in rows:
            print(f"   {row['name']}: {_fmt(row.get('value'))} {row.get('unit', '')}"
                  f"  (goal {row.get('goal', '-')})", flush=True)
        print(f'   [{time.perf_counter() - start:.1f} s]', flush=True)
    meta = {'date': datetime.datetime.now().isoformat(timespec='seconds'),
            'python': platform.python_version(), 'machine': platform.machine(),
            'cpus': os.cpu_count(),
            # the machine's speed before and after (bench_machine.py): compare days by it
            'machine_reference_before': machine_before, 'machine_reference_after': reference()}
    os.makedirs(args.out_dir, exist_ok=True)
    with open(os.path.join(args.out_dir, 'suite.json'), 'w', encoding='utf-8') as handle:
        json.dump({'meta': meta, 'results': results, 'failed': failed}, handle, indent=2)
    with open(os.path.join(args.out_dir, 'suite.md'), 'w', encoding='utf-8') as handle:
        handle.write(f"# Benchmarks ({meta['date']}, {meta['cpus']} CPUs, "
                     f"Python {meta['python']})\n\n{table(results)}\n")
        if failed:
            handle.write('\nFAILED: ' + ', '.join(failed) + '\n')
    print(table(results))
    print(f"wrote {os.path.join(args.out_dir, 'suite.json')} and suite.md")
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
