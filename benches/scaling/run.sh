#!/usr/bin/env bash
# Time per load step against free DOFs: the default AR 1 cell scene in square
# boxes of growing side (n_el 4, 3 mg/ml, 0 to 25 % in 5 steps), one core each,
# through `fibernet bench`; prints a table and the least-squares exponent of
# solve time per step against DOFs (log-log).
#
#   benches/scaling/run.sh [OUTDIR] [SIDES_UM...]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="${1:-scaling}"; shift || true
sides=("$@"); [ ${#sides[@]} -gt 0 ] || sides=(40 70 100 150 220 320)
bin="$root/target/release/fibernet"
mkdir -p "$out"
for w in "${sides[@]}"; do
  "$bin" bench "$root/data/scenes/single-cell-ar1-100um.toml" \
    --set domain.width_um="$w" --set domain.height_um="$w" \
    --set contraction.max=0.25 --set contraction.step=0.05 \
    --json "$out/side$w.json" > /dev/null 2> "$out/side$w.log"
done
python3 - "$out" "${sides[@]}" <<'PY'
import json, math, sys
out, sides = sys.argv[1], sys.argv[2:]
rows = []
print("| box (um) | free DOFs | iterations | factorisations | solve per step (s) | factorisation share | peak memory (MB) |")
print("|---|---|---|---|---|---|---|")
for w in sides:
    b = json.load(open(f"{out}/side{w}.json"))
    t = b["time_s"]
    solve = (t["assembly"] + t["factorization"] + t["solve"] + t["line_search"]
             + t.get("local_solves", 0.0) + t["stepping"])
    per = solve / b["steps_converged"]
    rows.append((b["free_dofs"], per))
    print(f"| {w} | {b['free_dofs']} | {b['newton_iterations']} | {b['factorizations']} "
          f"| {per:.3f} | {t['factorization'] / solve:.0%} | {b['peak_rss_mb']:.0f} |")
xs = [math.log(n) for n, _ in rows]; ys = [math.log(p) for _, p in rows]
mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
k = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
print(f"\nsolve time per step ~ DOF^{k:.2f} (least squares over {len(rows)} sizes)")
PY
