#!/usr/bin/env bash
# The optimiser, Rust against scipy, on this machine, in one go:
#   1. criterion (benches/optimise.rs): one six-DOF evaluation, the SLP runs of the A.4
#      absorber and of the main job, the main job end to end in memory;
#   2. the main job through the binary (`optimise mounts studies/hillman_minx_1968.toml`),
#      timed with hyperfine if installed (else bash `time`), best of 5; and the README's
#      main job (`optimise mounts studies/hillman_minx_1968_shake.toml`, three load cases)
#      on 2 and 1 threads, best of 5, wall and CPU (GNU time);
#   3. benches/optimise_scipy.py: the same two problems in numpy, solved with SLSQP and
#      differential evolution (seeded), compared with the Rust optimum.csv of each study;
# then a side-by-side summary: time to optimum, ratios, objective agreement, the aims.
#
#   benches/compare_optimise.sh                 # everything (about two minutes)
#   SKIP_BENCH=1 benches/compare_optimise.sh    # reuse target/criterion from the last bench run
#   SKIP_DE_MAIN=1 benches/compare_optimise.sh  # leave out DE on the six-DOF job (~75 s)
#
# Needs python3 (3.11+, for tomllib) with numpy and scipy.
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$PWD
PY=${PYTHON:-python3}
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/compare_optimise.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

echo "== machine"
MODEL=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)
CPUS=$(nproc)
echo "$MODEL, $CPUS CPUs; load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "rustc $(rustc --version | cut -d' ' -f2)"

cargo build --release --quiet
BIN=$TARGET/release/optimise

if [[ -z "${SKIP_BENCH:-}" ]]; then
    echo
    echo "== cargo bench --bench optimise"
    cargo bench --bench optimise 2>&1 | grep -Ev '^(Benchmarking .*(Warming up|Collecting|Analyzing)|$)' || true
fi

echo
echo "== Rust optima (optimum.csv of each study)"
"$BIN" mounts studies/shake_absorber_a4.toml --out "$WORK/a4" >"$WORK/a4.txt"
"$BIN" mounts studies/hillman_minx_1968.toml --out "$WORK/main" >"$WORK/main.txt"
head -1 "$WORK/a4.txt" "$WORK/main.txt"

echo
echo "== the main job through the binary, best of 5"
if command -v hyperfine >/dev/null; then
    hyperfine --warmup 1 --runs 5 --export-json "$WORK/hyperfine.json" \
        "$BIN mounts studies/hillman_minx_1968.toml --out $WORK/main_timed" \
        "env RAYON_NUM_THREADS=1 $BIN mounts studies/hillman_minx_1968.toml --out $WORK/main_timed1"
else
    for i in 1 2 3 4 5; do
        s=$(date +%s.%N)
        "$BIN" mounts studies/hillman_minx_1968.toml --out "$WORK/main_timed" >/dev/null
        e=$(date +%s.%N)
        echo "$s $e" | awk '{printf "%.4f\n", $2 - $1}'
    done | tee "$WORK/times.txt"
fi

echo
echo "== the README's main job (shake study, three load cases) through the binary, best of 5"
# Wall and CPU (user + system) of each run from /usr/bin/time when present (GNU time), else
# wall alone from date; the fastest run's figures are printed, with the load at the time.
for threads in 2 1; do
    : >"$WORK/shake_$threads.txt"
    for i in 1 2 3 4 5; do
        if [[ -x /usr/bin/time ]]; then
            RAYON_NUM_THREADS=$threads /usr/bin/time -f "%e %U %S" -o "$WORK/shake_run.txt" \
                "$BIN" mounts studies/hillman_minx_1968_shake.toml --out "$WORK/shake_timed" >/dev/null
            cat "$WORK/shake_run.txt" >>"$WORK/shake_$threads.txt"
        else
            s=$(date +%s.%N)
            RAYON_NUM_THREADS=$threads "$BIN" mounts studies/hillman_minx_1968_shake.toml \
                --out "$WORK/shake_timed" >/dev/null
            e=$(date +%s.%N)
            echo "$s $e" | awk '{printf "%.4f nan nan\n", $2 - $1}' >>"$WORK/shake_$threads.txt"
        fi
    done
    sort -n "$WORK/shake_$threads.txt" | head -1 | awk -v t="$threads" -v load="$(cut -d' ' -f1-3 /proc/loadavg)" \
        '{printf "shake main job, %s thread(s), best of 5: %.2f s wall, %.2f s CPU (user %.2f + sys %.2f); load %s\n", t, $1, $2 + $3, $2, $3, load}' \
        | tee -a "$WORK/shake_summary.txt"
done

echo
echo "== scipy (benches/optimise_scipy.py)"
"$PY" benches/optimise_scipy.py --rust-a4 "$WORK/a4" --rust-main "$WORK/main" \
    --json "$WORK/scipy.json" ${SKIP_DE_MAIN:+--skip-de-main}

echo
echo "== summary"
MODEL="$MODEL" CPUS="$CPUS" CRIT="$TARGET/criterion" WORK="$WORK" "$PY" - <<'EOF'
import json, os, re

crit, work = os.environ["CRIT"], os.environ["WORK"]


def criterion(group, name):
    with open(os.path.join(crit, group, name, "new", "estimates.json")) as fh:
        e = json.load(fh)
    return e["mean"]["point_estimate"] * 1e-9, e["median"]["point_estimate"] * 1e-9


def rust_sqp_evaluations(folder):
    with open(os.path.join(folder, "report.md")) as fh:
        for line in fh:
            m = re.match(r"\|\s*sqp\s*\|[^|]*\|\s*(\d+)\s*\|", line)
            if m:
                return int(m.group(1))
    return None


hf = os.path.join(work, "hyperfine.json")
if os.path.exists(hf):
    with open(hf) as fh:
        runs = json.load(fh)["results"]
    times = runs[0]["times"]
    one = runs[1]["times"]
    how = f"hyperfine, 5 runs; on one thread best {min(one):.3f} s"
else:
    with open(os.path.join(work, "times.txt")) as fh:
        times = [float(t) for t in fh.read().split()]
    how = "bash, 5 runs"
with open(os.path.join(work, "scipy.json")) as fh:
    scipy = json.load(fh)

ev_mean, _ = criterion("evaluations", "evaluate_six_dof")
slp = {
    "A.4 absorber": criterion("optimise", "slp_absorber_a4")[0],
    "main job (six-DOF)": criterion("optimise", "slp_six_dof")[0],
}
rust_evals = {
    "A.4 absorber": rust_sqp_evaluations(os.path.join(work, "a4")),
    "main job (six-DOF)": rust_sqp_evaluations(os.path.join(work, "main")),
}
job_mean, _ = criterion("optimise", "main_job_six_dof")
shake_mean, _ = criterion("optimise", "main_job_shake")
with open(os.path.join(work, "shake_2.txt")) as fh:
    shake_wall = min(float(line.split()[0]) for line in fh if line.strip())

print(f"machine: {os.environ['MODEL']}, {os.environ['CPUS']} CPUs")
print(f"Rust, one six-DOF evaluation (objective + constraints): {ev_mean * 1e6:.1f} µs "
      f"= {1 / ev_mean:,.0f} evaluations/s")
print(f"Rust main job end to end: in process {job_mean:.3f} s (criterion mean); binary best "
      f"{min(times):.3f} s, mean {sum(times) / len(times):.3f} s ({how}); aim < 2 s: "
      f"{'met' if min(times) < 2 else 'NOT met'}")
print(f"Rust README main job (shake study): in process {shake_mean:.3f} s (criterion mean); "
      f"binary best {shake_wall:.3f} s on 2 threads; aim < 2 s: "
      f"{'met' if shake_wall < 2 else 'NOT met'}")
with open(os.path.join(work, "shake_summary.txt")) as fh:
    print(fh.read(), end="")
print()
head = f"{'problem':20s} {'solver':24s} {'time to optimum':>16s} {'evaluations':>11s} " \
       f"{'objective':>11s} {'vs Rust':>9s} {'scipy/Rust':>10s}"
print(head)
print("-" * len(head))
verdicts = []
for problem in ["A.4 absorber", "main job (six-DOF)"]:
    rows = [r for r in scipy if r["problem"] == problem]
    ref = rows[0]["rust_objective"] if rows else float("nan")
    print(f"{problem:20s} {'Rust SLP':24s} {slp[problem] * 1e3:13.2f} ms "
          f"{rust_evals[problem] or 0:11d} {ref:11.6g} {'':>9s} {'1':>10s}")
    for r in rows:
        ratio = r["seconds"] / slp[problem]
        same = abs(r["objective_rel_diff"]) <= 0.005 and r["max_violation"] <= 1e-6
        verdicts.append((problem, r["solver"], ratio, same))
        print(f"{'':20s} {r['solver']:24s} {r['seconds'] * 1e3:13.1f} ms "
              f"{r['evaluations']:11d} {r['objective']:11.6g} "
              f"{100 * r['objective_rel_diff']:+8.3f}% {ratio:9.0f}×")
    for r in rows:
        dx = max(abs(x / y - 1) if y else abs(x - y) for x, y in zip(r["x"], r["rust_x"]))
        print(f"{'':20s}   {r['solver']}: {r['seconds'] / r['evaluations'] * 1e3:.2f} ms per "
              f"evaluation; largest variable difference to the Rust optimum {100 * dx:.2f} %")
print()
for problem, solver, ratio, same in verdicts:
    print(f"aim ≥ 20× faster than {solver} to the same optimum (within 0.5 %) on {problem}: "
          f"{'met' if ratio >= 20 and same else 'NOT met'} ({ratio:.0f}×, "
          f"{'same optimum' if same else 'different optimum'})")
EOF
