#!/usr/bin/env bash
# Rust (criterion, benches/frf.rs) vs numpy (benches/frf_numpy.py) on the six-DOF FRF of
# studies/hillman_minx_1968.toml, "full" case, 10 000 points 0.5–100 Hz, on this machine;
# then the floating-point bound of one 6×6 complex LU solve per point.
#
#   benches/compare_frf.sh            # everything (cargo bench takes a few minutes)
#   SKIP_BENCH=1 benches/compare_frf.sh   # reuse target/criterion from the last bench run
#
# Needs python3 with numpy (threadpoolctl optional). Prints a side-by-side summary at the end.
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$PWD
PY=${PYTHON:-python3}
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/compare_frf.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

echo "== machine"
MODEL=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)
CPUS=$(nproc)
MHZ=$(awk -F: '/^cpu MHz/ {gsub(/ /, "", $2); print $2; exit}' /proc/cpuinfo)
FLAGS=$(lscpu | sed -n 's/^Flags:[[:space:]]*//p')
has() { [[ " $FLAGS " == *" $1 "* ]] && echo yes || echo no; }
echo "$MODEL, $CPUS CPUs, cpu MHz $MHZ, FMA $(has fma), AVX2 $(has avx2), AVX-512F $(has avx512f)"
echo "rustc $(rustc --version | cut -d' ' -f2), RUSTFLAGS='${RUSTFLAGS:-}'"

# Do not overlap another cargo build on this 2-core machine: wait (up to 5 min) for it.
for _ in $(seq 60); do
    pgrep -x cargo >/dev/null || break
    echo "(waiting for another cargo process to finish)"
    sleep 5
done

if [[ -z "${SKIP_BENCH:-}" ]]; then
    echo
    echo "== cargo bench --bench frf"
    cargo bench --bench frf 2>&1 | grep -Ev '^(Benchmarking .*(Warming up|Collecting|Analyzing)|$)' || true
fi

echo
echo "== Rust reference: optimise frf --grid 0.5:100:1000"
cargo run --release --quiet -- frf studies/hillman_minx_1968.toml --grid 0.5:100:1000 --out "$WORK/frf" >/dev/null
ls "$WORK/frf/frf.csv" >/dev/null

echo
echo "== numpy, environment as is"
"$PY" benches/frf_numpy.py --reference "$WORK/frf/frf.csv" --label as_is | tee "$WORK/np_as_is.txt"
echo
echo "== numpy, env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE"
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$PY" benches/frf_numpy.py --label unset | tee "$WORK/np_unset.txt"

echo
echo "== summary"
MODEL="$MODEL" MHZ="$MHZ" FLAGS="$FLAGS" CRIT="$TARGET/criterion" WORK="$WORK" "$PY" - <<'EOF'
import json, os

crit, work = os.environ["CRIT"], os.environ["WORK"]
flags = set(os.environ["FLAGS"].split())
mhz = float(os.environ["MHZ"])


def est_ns(group, name):
    """Criterion's estimate (slope when it fits one, else mean), ns per iteration."""
    with open(os.path.join(crit, group, name, "new", "estimates.json")) as fh:
        e = json.load(fh)
    return (e.get("slope") or e["mean"])["point_estimate"]


def best_ns(group, name):
    """Fastest criterion sample, ns per iteration: best-of, as the numpy script reports, so
    that load from other jobs on this shared machine weighs on neither side."""
    with open(os.path.join(crit, group, name, "new", "sample.json")) as fh:
        smp = json.load(fh)
    return min(t / i for t, i in zip(smp["times"], smp["iters"]))


def numpy_result(path):
    for line in open(path):
        if line.startswith("RESULT "):
            return json.loads(line[7:])
    raise SystemExit(f"no RESULT line in {path}")


N = 10_000
point = best_ns("frf", "outputs_into_1thread") / N       # ns per point, one point at a time
sweep_all = best_ns("frf", "sweep_all_threads") / N
sweep_one = best_ns("frf", "sweep_1thread_pool") / N
one = best_ns("frf", "sweep_into_1thread_pool") / N      # the 1-thread figure compared
flat_all = best_ns("frf", "sweep_into_all_threads") / N
scalar_raw = best_ns("kernel", "solve_complex_6x6")
copy = best_ns("kernel", "copy_only_6x6")
scalar = scalar_raw - copy
LANES = 16                                               # systems per lockstep_6x6 call
kernel = best_ns("kernel", "lockstep_6x6") / LANES       # ns per system, loads included
kernel_mean = est_ns("kernel", "lockstep_6x6") / LANES
one_mean = est_ns("frf", "sweep_into_1thread_pool") / N
peak_measured = 16 * 8 * 2 * 10_000 / best_ns("peak", "fma_zmm") * 1e9  # flop/s
npa, npu = numpy_result(f"{work}/np_as_is.txt"), numpy_result(f"{work}/np_unset.txt")

# Flops of one n×n complex solve, Gaussian elimination with one right-hand side:
# complex mul = 6 real flops, add/sub = 2, reciprocal 1/z = conj(z)/|z|² = 2 mul + 1 add + 1 div
# + 2 mul = 6. Pivot search (|a|² comparisons) and row swaps are not counted.
n = 6
m = [n - k - 1 for k in range(n)]                 # rows below the pivot at step k
recip = 6 * n                                      # one 1/pivot per column
factors = 6 * sum(m)                               # l_rk = a_rk · (1/a_kk)
update = 8 * sum(x * x for x in m)                 # a_rc -= l_rk a_kc  (mul + sub)
forward = 8 * sum(m)                               # b_r -= l_rk b_k
back = 8 * sum(m) + 6 * n                          # s -= a_kc x_c, x_k = s · (1/a_kk)
flops = recip + factors + update + forward + back

fma = "fma" in flags
width = 8 if "avx512f" in flags else 4 if "avx2" in flags or "avx" in flags else 2
ports = 2                                          # assumed: two FMA/vector-FP ports per core
peak_fpc = ports * width * (2 if fma else 1)
peak = peak_fpc * mhz * 1e6
bound_ns = flops / peak * 1e9
# What the default x86-64 target (SSE2: 2 doubles, no FMA) can issue: 2 ports × 2 lanes.
base_fpc = 2 * 2
base_ns = flops / (base_fpc * mhz * 1e6) * 1e9


def row(label, value):
    print(f"  {label:<60} {value}")


# The bound takes the higher of the measured and the nominal peak, so a slow peak sample
# can only make the ratio look worse.
peak_used = max(peak_measured, peak)
measured_bound_ns = flops / peak_used * 1e9
print(f"machine: {os.environ['MODEL']}, {mhz:.0f} MHz; Rust figures are criterion's fastest sample")
row("Rust sweep_into, 1-thread rayon pool (flat buffer)", f"{one / 1e3:8.4f} us/point  ({1e9 / one:12.0f} points/s; mean {one_mean / 1e3:.4f})")
row("Rust sweep_into, rayon global pool (all threads)", f"{flat_all / 1e3:8.4f} us/point  ({1e9 / flat_all:12.0f} points/s)")
row("Rust sweep (Vec<Vec<_>>), 1-thread rayon pool", f"{sweep_one / 1e3:8.4f} us/point  ({1e9 / sweep_one:12.0f} points/s)")
row("Rust sweep (Vec<Vec<_>>), rayon global pool (all threads)", f"{sweep_all / 1e3:8.4f} us/point  ({1e9 / sweep_all:12.0f} points/s)")
row("Rust outputs_into loop, one point at a time", f"{point / 1e3:8.4f} us/point  ({1e9 / point:12.0f} points/s)")
row("Rust kernel lockstep_6x6 (16 systems per call)", f"{kernel:8.1f} ns/system (loading the inputs included; mean {kernel_mean:.1f})")
row("Rust kernel solve_complex_in_place 6x6, one system", f"{scalar:8.1f} ns/solve (timed {scalar_raw:.1f} incl. {copy:.1f} ns input copy)")
for tag, r in (("as is", npa), ("OPENBLAS_* unset", npu)):
    row(f"numpy {r['numpy']} ({tag}): assembly+solve+outputs", f"{r['all_us_per_point']:8.4f} us/point  ({r['all_points_per_s']:12.0f} points/s)")
    row(f"numpy ({tag}): solve only", f"{r['solve_us_per_point']:8.4f} us/point")
best_np = min(npa["all_us_per_point"], npu["all_us_per_point"])
best_np_solve = min(npa["solve_us_per_point"], npu["solve_us_per_point"])
row("ratio numpy (i) / Rust sweep_into 1 thread, per point", f"{best_np * 1e3 / one:8.1f} x   (aim >= 10)")
row("ratio numpy (ii) solve only / Rust lockstep kernel", f"{best_np_solve * 1e3 / kernel:8.1f} x")
if "max_rel_diff" in npa:
    row("max relative |H| difference numpy vs Rust", f"{npa['max_rel_diff']:.3e} over {npa['compared']} values")
print(f"flops of one {n}x{n} complex LU + forward/back substitution, 1 RHS: {flops}")
print(f"  (1/pivot {recip}, multipliers {factors}, trailing update {update}, forward {forward}, back {back};")
print(f"   complex mul = 6, add = 2, reciprocal = 6; pivot search not counted)")
row("measured peak, independent AVX-512 FMAs (peak/fma_zmm)", f"{peak_measured / 1e9:8.1f} GFLOP/s per core")
row("floating-point bound, one 6x6 complex solve", f"{measured_bound_ns:8.2f} ns (at {peak_used / 1e9:.1f} GFLOP/s)")
row("Rust lockstep kernel / bound", f"{kernel / measured_bound_ns:8.2f} x   (aim <= 3)")
row("Rust sweep_into per point (assembly + solve + outputs) / bound", f"{one / measured_bound_ns:8.2f} x")
print(f"nominal: {ports} ports x {width} doubles x {2 if fma else 1} (FMA {'yes' if fma else 'no'}) = {peak_fpc} flops/cycle"
      f" x {mhz:.0f} MHz = {peak / 1e9:.1f} GFLOP/s; bound {bound_ns:.2f} ns (the measured peak runs above nominal clock)")
row(f"bound for the default x86-64 target (SSE2, {base_fpc} flops/cycle)", f"{base_ns:8.2f} ns")
EOF
