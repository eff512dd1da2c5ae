#!/usr/bin/env bash
# Rebuild every committed report from the shipped studies (run from the repository root).
# `mounts` runs last in each folder: its reproduction.csv covers every seed of the study.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release
bin=target/release/optimise
run() { "$bin" "$@" > /dev/null; }
for s in hillman_minx_1968 hillman_minx_1968_shake; do
  rm -rf "reports/$s"
  for c in modes summary frf mounts; do run "$c" "studies/$s.toml"; done
done
run simulate studies/hillman_minx_1968.toml --out reports/hillman_minx_1968_drop
for s in quarter_car_a3 shake_absorber_a4; do
  rm -rf "reports/$s"
  for c in modes summary frf mounts; do run "$c" "studies/$s.toml"; done
done
rm -rf reports/damper_a5 reports/quarter_car_road_comfort
for c in modes summary; do run "$c" studies/damper_a5.toml; done
run mounts studies/quarter_car_road_comfort.toml
run linearise studies/damper_linearisation_a2_1.toml
rm -rf reports/hillman_minx_1968_powertrain
run powertrain studies/hillman_minx_1968_powertrain.toml
