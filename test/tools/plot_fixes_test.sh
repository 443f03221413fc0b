#!/bin/sh
# scripts/plot-fixes draws a PNG from fix lines and a truth file, draws one without the truth, and
# fails with a message on input with no fix in it.
# usage: plot_fixes_test.sh SOURCE_DIR OUT_DIR
set -eu
src=$1 out=$2
plot="/usr/bin/python3 $src/scripts/plot-fixes"
data=$src/test/tools/data
mkdir -p "$out"
rm -f "$out/with_truth.png" "$out/no_truth.png"
$plot "$data/hil_fixes.jsonl" --truth "$data/hil_truth.json" -o "$out/with_truth.png" --title fixture
$plot - -o "$out/no_truth.png" < "$data/hil_fixes.jsonl"
for f in with_truth no_truth; do
  test -s "$out/$f.png" || { echo "FAIL: $f.png empty or missing"; exit 1; }
  [ "$(head -c 8 "$out/$f.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
    { echo "FAIL: $f.png is not a PNG"; exit 1; }
done
if grep -v '"type":"fix"' "$data/hil_fixes.jsonl" | $plot - -o "$out/none.png" 2> "$out/none.err"; then
  echo "FAIL: no fix lines, yet a plot"; exit 1
fi
grep -q "plot-fixes: no fix lines in -" "$out/none.err" || { echo "FAIL: no message"; cat "$out/none.err"; exit 1; }
echo "plot-fixes: passed"
