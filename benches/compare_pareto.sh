#!/usr/bin/env bash
# The README's shake-against-noise front (studies/hillman_minx_1968_shake.toml, [pareto]):
# the Rust ε-constraint front against pymoo's NSGA-II on the same problem ported to numpy
# (benches/compare_pareto.py), same machine, same run (issue 11, Speed).
#
#   benches/compare_pareto.sh                      # NSGA-II budgets: the Rust's evaluation count, 20 000
#   BUDGETS=2300,20000 benches/compare_pareto.sh   # other budgets
#
# Rust walls, one run each, through the release binary with files written:
#   (a) the whole main job (multi-start, Nelder–Mead cross-check, two 41×41 carpets, front);
#   (b) optimum + front: a temporary copy of the study without its [[carpet]] sections and
#       cross-check — the front needs the multi-start's optimum (its first anchor), so this
#       is the least the binary can run to produce the front; also on one thread;
#   (c) optimum alone (no carpets, no cross-check, no [pareto]): (b) − (c) is the front's own
#       cost beyond the optimum it starts from.
# Then the Python: the port checked against (a)'s optimum.csv and pareto.csv, NSGA-II timed
# per budget, hypervolumes by pymoo's HV at the reference point (a) printed.
#
# Needs python3 (3.11+, for tomllib); installs numpy and pymoo into a venv under target/ if
# the interpreter lacks them (pip, PyPI).
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$PWD
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/compare_pareto.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
STUDY=studies/hillman_minx_1968_shake.toml

PY=${PYTHON:-python3}
if ! "$PY" -c 'import numpy, pymoo' 2>/dev/null; then
    VENV=$TARGET/pareto-venv
    if [[ ! -x $VENV/bin/python ]]; then
        echo "(installing numpy and pymoo into $VENV)"
        "$PY" -m venv "$VENV"
        "$VENV/bin/python" -m pip install --quiet --upgrade pip
    fi
    "$VENV/bin/python" -m pip install --quiet numpy pymoo
    PY=$VENV/bin/python
fi

echo "== machine"
echo "$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1), $(nproc) CPUs; rustc $(rustc --version | cut -d' ' -f2)"
echo "uptime before: $(uptime)"

# Do not overlap another cargo build on this 2-core machine: wait (up to 5 min) for it.
for _ in $(seq 60); do
    pgrep -x cargo >/dev/null || break
    echo "(waiting for another cargo process to finish)"
    sleep 5
done
cargo build --release --quiet
BIN=$TARGET/release/optimise

# The study without some sections, beside the rigid counterpart it names.
cp studies/hillman_minx_1968.toml "$WORK/"
strip_study() { # $1 out, then the section headers to drop ("[[carpet]]", "[pareto]")
    local out=$1
    shift
    "$PY" - "$STUDY" "$out" "$@" <<'EOF'
import sys
src, out, drop = sys.argv[1], sys.argv[2], set(sys.argv[3:])
keep, lines = True, []
for line in open(src, encoding="utf-8"):
    head = line.split("#")[0].strip()
    if head.startswith("["):
        keep = head not in drop
    if keep and not (head.startswith("cross_checks") and "cross_checks" in drop):
        lines.append(line)
open(out, "w", encoding="utf-8").writelines(lines)
EOF
}
strip_study "$WORK/front.toml" "[[carpet]]" cross_checks
strip_study "$WORK/optimum.toml" "[[carpet]]" "[pareto]" cross_checks

wall() { # label, then the command; prints "label seconds"
    local label=$1
    shift
    local s e
    s=$(date +%s.%N)
    "$@" >"$WORK/$label.txt" 2>"$WORK/$label.err"
    e=$(date +%s.%N)
    echo "$label $(echo "$s $e" | awk '{printf "%.3f", $2 - $1}')" | tee -a "$WORK/walls.txt"
}

echo
echo "== Rust walls (one run each)"
wall main "$BIN" mounts "$STUDY" --out "$WORK/main"
wall front "$BIN" mounts "$WORK/front.toml" --out "$WORK/front"
wall front_1thread env RAYON_NUM_THREADS=1 "$BIN" mounts "$WORK/front.toml" --out "$WORK/front1"
wall optimum "$BIN" mounts "$WORK/optimum.toml" --out "$WORK/optimum"
grep -h "^front " "$WORK/main.txt" "$WORK/front.txt"
if ! cmp -s "$WORK/main/pareto.csv" "$WORK/front/pareto.csv"; then
    echo "note: the front without carpets and cross-check differs from the main job's"
fi

echo
echo "== numpy port + pymoo NSGA-II (benches/compare_pareto.py)"
"$PY" benches/compare_pareto.py --rust "$WORK/main" --stdout "$WORK/main.txt" \
    ${BUDGETS:+--budgets "$BUDGETS"} --json "$WORK/py.json" | tee "$WORK/py.txt"
echo "uptime after: $(uptime)"

echo
echo "== side by side (one run; reference point as the Rust printed it)"
WORK="$WORK" "$PY" - <<'EOF'
import json, os

work = os.environ["WORK"]
walls = dict(line.split() for line in open(os.path.join(work, "walls.txt")))
walls = {k: float(v) for k, v in walls.items()}
r = json.load(open(os.path.join(work, "py.json")))
ref = r["reference"]
print(f"reference point ({ref[0]}, {ref[1]}); port max relative difference {r['port_max_rel_diff']:.1e} "
      f"({r['port_worst']}); numpy {r['numpy_ms_per_evaluation']:.1f} ms per evaluation")
head = f"{'run':46s} {'evaluations':>11s} {'wall s':>8s} {'hypervolume':>12s} {'points':>6s}"
print(head)
print("-" * len(head))
front_wall = walls["front"]
print(f"{'Rust: whole main job (carpets, cross-check)':46s} {'':>11s} {walls['main']:8.2f} {r['rust_hv_pymoo']:12.6g} {r['rust_points']:6d}")
print(f"{'Rust: optimum + front, 2 threads':46s} {r['rust_evaluations']:11d} {walls['front']:8.2f} {r['rust_hv_pymoo']:12.6g} {r['rust_points']:6d}")
print(f"{'Rust: optimum + front, 1 thread':46s} {r['rust_evaluations']:11d} {walls['front_1thread']:8.2f} {'':>12s} {'':>6s}")
print(f"{'Rust: optimum alone (front = difference)':46s} {r['rust_multistart_evaluations']:11d} {walls['optimum']:8.2f} {'':>12s} {'':>6s}")
for n in r["nsga2"]:
    print(f"{'NSGA-II pop 100, seed ' + str(r['seed']) + ': res.F':46s} {n['evaluations']:11d} {n['seconds']:8.2f} {n['hv_res']:12.6g} {n['res_points']:6d}")
    print(f"{'   same run: every feasible design it evaluated':46s} {'':>11s} {'':>8s} {n['hv_archive']:12.6g} {n['archive_points']:6d}")
print(f"(Rust's own hypervolume figure {r['rust_hv']}; by pymoo's HV {r['rust_hv_pymoo']:.6g})")
for n in r["nsga2"]:
    ratio = n["seconds"] / front_wall
    met = r["rust_hv_pymoo"] >= n["hv_archive"] and ratio >= 20
    print(f"aim vs NSGA-II at {n['evaluations']} evaluations: hypervolume {r['rust_hv_pymoo']:.6g} vs "
          f"{n['hv_res']:.6g} (res.F) / {n['hv_archive']:.6g} (all evaluated), time "
          f"{front_wall:.2f} s vs {n['seconds']:.2f} s = 1/{ratio:.1f}: {'met' if met else 'NOT met'}")
EOF
