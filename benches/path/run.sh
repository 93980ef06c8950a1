#!/usr/bin/env bash
# The path-tolerance study: the quick preset's single cells (AR 1, 4, 16),
# its AR 16 pair 50 um apart and the 3 mg/ml shear box, four seeds each, on
# the path of each tolerance given (default: inf, the uncontrolled path, and
# 0.5, 0.25, 0.125, 0.0625), analysed and compared against the finest.
#
#   benches/path/run.sh [OUTDIR] [TOL ...]
#
# Needs a release build (cargo build --release) and Python with h5py, numpy
# and (for the chart) matplotlib. Every tolerance is one `fibernet sweep -j 2`
# (resumable: rerun to finish) and one `fibernet analyze`; the table goes to
# stdout and OUTDIR/table.md, the chart to OUTDIR/path_tolerance.png.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="${1:-path-study}"
shift || true
tols=("$@")
[ ${#tols[@]} -gt 0 ] || tols=(0.0625 0.125 0.25 0.5 inf)
bin="$root/target/release/fibernet"
mkdir -p "$out"
names=()
for t in "${tols[@]}"; do
  name="tol-$t"
  sed -e "s/NAME/path-$name/" -e "s/TOL/$t/g" "$root/benches/path/study.toml" > "$out/$name.toml"
  "$bin" sweep "$out/$name.toml" -o "$out/$name.h5" -j 2 -q
  "$bin" analyze "$out/$name.h5" > /dev/null
  names+=("$name")
done
python3 "$root/benches/path/compare.py" "$out" "${names[@]}"
