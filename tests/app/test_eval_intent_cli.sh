#!/usr/bin/env bash
# End-to-end test of the design-intent score in `prismcad eval` (issue 19): the DeepCAD fixtures of
# tests/data/cad_json (a plate with two equal holes, a bushing) and a synthetic sample evaluated in one
# run; the JSON lines of the DeepCAD parts carry an "intent" object with the ground-truth counts known
# for these parts and result counts, the sample's line none (a grid has no curves); the table has the
# design-intent section with its columns, and --merge prints the same section again; bench-equal runs
# on two synthetic parts and writes consistent counts.
#   test_eval_intent_cli.sh PRISMCAD_BINARY SOURCE_DIR
set -u
BIN="$1"; SRC="$2"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
export OPENBLAS_NUM_THREADS=1
pass=0; fail=0
. "$SRC/tests/common/cli_checks.sh"  # check
line_of() { grep -F "\"input\":\"$1\"" "$2"; }  # line_of INPUT FILE
has() { grep -q -- "$2" <<<"$1" || { echo "lacks '$2': $1"; return 1; }; }
lacks() { ! grep -q -- "$2" <<<"$1" || { echo "has '$2': $1"; return 1; }; }
intent_section() { sed -n '/#### Design intent/,/^Shares over/p' "$1"; }

mkdir -p "$T/in"
cp "$SRC/tests/data/cad_json/deepcad_plate_holes.json" "$SRC/tests/data/cad_json/deepcad_bushing.json" "$T/in/"
"$BIN" synth -n 1 --seed 2000001 --threads 0 -o "$T/in" >/dev/null 2>"$T/synth.err" || { cat "$T/synth.err"; exit 1; }
"$BIN" eval "$T/in" --round 0 --out "$T/r.jsonl" --table "$T/r.md" >"$T/out" 2>"$T/err"
check "eval exits 0" test $? -eq 0
check "three lines" test "$(wc -l <"$T/r.jsonl")" -eq 3
plate="$(line_of "$T/in/deepcad_plate_holes.json" "$T/r.jsonl")"
check "plate: ground-truth circles" has "$plate" '"intent":{[^}]*"gt_circles":2'
check "plate: ground-truth cylinders" has "$plate" '"intent":{[^}]*"gt_cylinders":2'
check "plate: ground-truth equal pairs" has "$plate" '"intent":{[^}]*"gt_equal_pairs":1'
check "plate: ground-truth through holes" has "$plate" '"intent":{[^}]*"gt_holes":2'
check "plate: result circles counted" has "$plate" '"intent":{[^}]*"circles":[0-2][,}]'
check "plate: result extrusions counted" has "$plate" '"intent":{[^}]*"extrusions":[0-9]'
bush="$(line_of "$T/in/deepcad_bushing.json" "$T/r.jsonl")"
check "bushing: three circles, three extrusions, no through hole" \
  bash -c "grep -q '\"gt_circles\":3' <<<'$bush' && grep -q '\"gt_extrusions\":3' <<<'$bush' && grep -q '\"gt_holes\":0' <<<'$bush'"
sample="$(line_of "$T/in/sample_000000" "$T/r.jsonl")"
check "sample line has no intent" lacks "$sample" '"intent"'
check "table has the intent section" grep -q '#### Design intent' "$T/r.md"
check "intent columns" grep -qF '| set | parts scored | circles found | circles, parts with ≤ 8 | cylindrical faces found | extrusion count right | multi-extrusion parts multi | through-hole count right | equal pairs kept |' "$T/r.md"
check "two parts scored, five circles" grep -qE '^\| all \| 2 \| [0-5] / 5 ' "$T/r.md"
"$BIN" eval --merge "$T/r.jsonl" >"$T/merged.md" 2>/dev/null
check "merge prints the same intent section" cmp -s <(intent_section "$T/r.md") <(intent_section "$T/merged.md")
check "merged intent section not empty" test -n "$(intent_section "$T/merged.md")"

# bench-equal on two synthetic parts with two circles or more: the counts are written.
"$BIN" bench-equal --n 2 --json "$T/eq.json" >"$T/eq.out" 2>"$T/eq.err"
check "bench-equal exits 0" test $? -eq 0
check "bench-equal prints the rate" grep -q 'false-fire rate' "$T/eq.out"
check "bench-equal JSON: two parts" grep -q '"parts": 2' "$T/eq.json"
for k in drawn reconstructed fired_parts right false unmatched false_pairs; do
  check "bench-equal JSON: $k" grep -q "\"$k\": " "$T/eq.json"
done
"$BIN" bench-equal --n 0 >/dev/null 2>&1
check "bench-equal rejects --n 0" test $? -ne 0

echo "eval intent CLI: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
