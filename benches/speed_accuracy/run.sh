#!/usr/bin/env bash
# Speed against accuracy on one scene: uniform n_el 2, 4, 8, the adaptive
# rule (network.element_length_um) and the two-pass refinement by the
# discretisation indicator (network.refine) against an n_el = 8 reference,
# plus a looser tolerance and the reuse of a held factor; one command
# regenerates the table and the chart.
#
#   benches/speed_accuracy/run.sh [SCENE.toml] [OUTDIR]
#
# Needs a release build (cargo build --release) and Python with h5py, numpy
# and (for the chart) matplotlib. Each setting is one `fibernet bench` run
# (one core); the table goes to stdout and OUTDIR/table.md, the chart to
# OUTDIR/speed_accuracy.png.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
scene="${1:-$root/data/scenes/single-cell-ar1-100um.toml}"
out="${2:-speed-accuracy}"
bin="$root/target/release/fibernet"
mkdir -p "$out"
common=(--set contraction.step=0.05)
runs=(
  "n8|network.n_el=8"
  "n4|network.n_el=4"
  "n2|network.n_el=2"
  "a05|network.element_length_um=0.5"
  "a1|network.element_length_um=1.0"
  "a2|network.element_length_um=2.0"
  "r05|network.n_el=2 network.refine.above_rad=0.05"
  "r10|network.n_el=2 network.refine.above_rad=0.1"
  "n4-tol1e-6|network.n_el=4 solver.newton.tolerances.residual_rel=1e-6"
  "n4-reuse|network.n_el=4 solver.newton.reuse_factor=true"
)
names=()
for r in "${runs[@]}"; do
  name="${r%%|*}"
  sets=()
  for s in ${r#*|}; do sets+=(--set "$s"); done
  "$bin" bench "$scene" "${sets[@]}" "${common[@]}" -o "$out/$name.h5" --json "$out/$name.json" \
    > /dev/null 2> "$out/$name.log"
  tail -2 "$out/$name.log" >&2
  names+=("$name")
done
python3 "$root/benches/speed_accuracy/compare.py" "$out" "${names[@]}" | tee "$out/table.md"
