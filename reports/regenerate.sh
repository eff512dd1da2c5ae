#!/usr/bin/env bash
# Rebuild every committed report from the shipped studies (run from the repository root).
# Every command gets its own `--out reports/<name>`: without it a run writes to the untracked
# `results/<stem>/` (DESIGN.md's output contract), never into the committed reports.
# `mounts` runs last in each folder: its reproduction.csv covers every seed of the study.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release
bin=target/release/optimise
run() { "$bin" "$@" > /dev/null; }
for s in hillman_minx_1968 hillman_minx_1968_shake quarter_car_a3 shake_absorber_a4; do
  rm -rf "reports/$s"
  # frf before summary: summary.md links the FRF plots, and summary.html inlines them.
  for c in modes frf summary mounts; do run "$c" "studies/$s.toml" --out "reports/$s"; done
done
rm -rf reports/hillman_minx_1968_drop
run simulate studies/hillman_minx_1968.toml --out reports/hillman_minx_1968_drop
rm -rf reports/damper_a5 reports/quarter_car_road_comfort reports/damper_linearisation_a2_1
for c in modes summary; do run "$c" studies/damper_a5.toml --out reports/damper_a5; done
run mounts studies/quarter_car_road_comfort.toml --out reports/quarter_car_road_comfort
run linearise studies/damper_linearisation_a2_1.toml --out reports/damper_linearisation_a2_1
rm -rf reports/hillman_minx_1968_powertrain
run powertrain studies/hillman_minx_1968_powertrain.toml --out reports/hillman_minx_1968_powertrain
