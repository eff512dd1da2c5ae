#!/usr/bin/env bash
# The powertrain layout optimisation (issue 13 §Speed), Rust against numpy/scipy, on this
# machine, in one go: criterion (benches/powertrain.rs) and its best-of-5 whole runs on one and
# two threads, then benches/powertrain_scipy.py's best of 3 serially and on 2 processes, then
# the ratios (same starts, same problem, same run).
#
#   benches/compare_powertrain.sh
#
# Needs python3 (3.11+, for tomllib) with numpy and scipy.
set -euo pipefail

cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/compare_powertrain.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

echo "== machine"
echo "$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1), $(nproc) CPUs; load average $(cut -d' ' -f1-3 /proc/loadavg)"

echo
echo "== cargo bench --bench powertrain"
cargo bench --bench powertrain 2>&1 | grep -Ev '^(Benchmarking .*(Warming up|Collecting|Analyzing)|$)' | tee "$WORK/rust.txt"

echo
echo "== scipy (benches/powertrain_scipy.py)"
"$PY" benches/powertrain_scipy.py | tee "$WORK/scipy.txt"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

echo
echo "== ratios (scipy / Rust, best whole runs of this invocation)"
WORK="$WORK" "$PY" - <<'PYEOF'
import os, re
w = os.environ["WORK"]
rust = {int(m[0]): (float(m[1]), float(m[2])) for m in re.findall(r"rust (\d) thread\(s\): best of 5 ([\d.]+) s wall, ([\d.]+) s CPU", open(f"{w}/rust.txt").read())}
sc = open(f"{w}/scipy.txt").read()
s1 = re.search(r"scipy 1 process\(es\): best of \d+ ([\d.]+) s wall, ([\d.]+) s CPU", sc)
s2 = re.search(r"scipy 2 process\(es\): best of \d+ ([\d.]+) s wall", sc)
print(f"serial: Rust 1 thread {rust[1][0]:.3f} s wall ({rust[1][1]:.3f} s CPU), scipy {float(s1[1]):.3f} s wall ({float(s1[2]):.3f} s CPU): "
      f"{float(s1[1]) / rust[1][0]:.1f}x wall, {float(s1[2]) / max(rust[1][1], 1e-9):.1f}x CPU")
print(f"2 cores: Rust 2 threads {rust[2][0]:.3f} s, scipy 2 processes {float(s2[1]):.3f} s: {float(s2[1]) / rust[2][0]:.1f}x; "
      f"aim < 1 s: {'met' if rust[2][0] < 1 else 'NOT met'}; aim >= 20x: {'met' if float(s2[1]) / rust[2][0] >= 20 else 'NOT met'}")
PYEOF
