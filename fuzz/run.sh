#!/usr/bin/env bash
# Coverage-guided fuzzing of the study reader for SECONDS seconds (default 600):
#   fuzz/run.sh 600
# libFuzzer through libfuzzer-sys on the stable toolchain: the SanitizerCoverage flags
# cargo-fuzz would pass, without a sanitizer (`-Zsanitizer` needs nightly). The corpus is
# seeded from studies/ and the init templates; crashes land in fuzz/artifacts/. Not CI.
set -euo pipefail
seconds="${1:-600}"
here="$(cd "$(dirname "$0")" && pwd)"
cd "$here"
mkdir -p corpus artifacts
for s in ../studies/*.toml; do cp -n "$s" corpus/ 2>/dev/null || true; done
if [ -x ../target/quick/optimise ]; then
  for t in quarter-car six-dof shake; do
    ../target/quick/optimise init "corpus/init_$t.toml" --template "$t" --force >/dev/null 2>&1 || true
  done
fi
export RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing -Cdebug-assertions"
# An explicit --target keeps the flags off build scripts and proc macros (as cargo-fuzz does).
target="$(rustc -vV | sed -n 's/^host: //p')"
cargo build --release -j1 --target "$target" --bin study_reader
exec "./target/$target/release/study_reader" corpus -artifact_prefix=artifacts/ \
  -max_total_time="$seconds" -max_len=65536 -timeout=20 -rss_limit_mb=1024 -print_final_stats=1
