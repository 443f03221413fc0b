#!/usr/bin/env bash
# `dss montecarlo` end to end at quick size: every figure's tables with the columns the plots and
# the issue rely on, bad arguments refused, and scripts/plot-montecarlo turning them into PNGs.
# Usage: cli_montecarlo_test.sh DSS_BINARY SOURCE_DIR
set -euo pipefail
dss=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

for f in 7 8 9 10; do
  "$dss" montecarlo --figure "$f" --quick --out "$work" 2>"$work/err$f.txt" >/dev/null ||
    fail "figure $f: $(cat "$work/err$f.txt")"
  grep -q "fixes/s" "$work/err$f.txt" || fail "figure $f printed no throughput"
done
for f in fig7 fig8; do
  header=$(head -1 "$work/$f.csv")
  for c in noise_m pred_north_m pred_east_m emp_north_m emp_east_m pred_geo_m emp_geo_m; do
    [[ ",$header," == *",$c,"* ]] || fail "$f.csv lacks column $c"
  done
  rows=$(($(wc -l <"$work/$f.csv") - 1))
  ((rows == 60)) || fail "$f.csv has $rows rows, expected 60"
done
# Fig. 7's first and last steps are the stated range: 6 m and 1800 m.
awk -F, 'NR == 2 && ($2 + 0 != 6) { exit 1 } END { if ($2 + 0 != 1800) exit 1 }' "$work/fig7.csv" ||
  fail "fig7.csv does not span 6 m ... 1800 m"
[[ $(($(wc -l <"$work/fig9_points.csv") - 1)) -eq 500 ]] || fail "fig9_points.csv is not 500 fixes"
grep -q '^predicted_3sigma,' "$work/fig9_ellipse.csv" || fail "no predicted ellipse"
grep -q '^strapdown,uniform-angle,10.0000,random,map-predicted,' "$work/fig10_threshold.csv" ||
  fail "fig10_threshold.csv lacks the strapdown row"
[[ $(($(wc -l <"$work/fig10_map.csv") - 1)) -eq 162 ]] || fail "fig10_map.csv is not 2 x 9 x 9"

# Refused: an unknown figure, a missing --out, an inverted range; outputs untouched.
rm -f "$work/fig7.csv"
! "$dss" montecarlo --figure 6 --out "$work" 2>/dev/null || fail "--figure 6 accepted"
! "$dss" montecarlo --figure 7 2>/dev/null || fail "missing --out accepted"
! "$dss" montecarlo --figure 7 --out "$work" --noise-min-m 10 --noise-max-m 5 2>/dev/null ||
  fail "inverted range accepted"
[[ ! -e "$work/fig7.csv" ]] || fail "a refused run wrote fig7.csv"
# (the help goes to a file first: grep -q closing the pipe early would kill dss with SIGPIPE)
"$dss" montecarlo --help > "$work/help.txt" || fail "--help failed"
grep -q -- "--figure" "$work/help.txt" || fail "--help lacks --figure"

"$dss" montecarlo --figure 7 --quick --out "$work" 2>/dev/null
/usr/bin/python3 "$src/scripts/plot-montecarlo" "$work" --dpi 40 >/dev/null
for f in fig7 fig8 fig9 fig10; do
  [[ -s "$work/$f.png" ]] || fail "no $f.png"
done
echo "cli_montecarlo_test: ok"
