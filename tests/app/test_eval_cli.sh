#!/usr/bin/env bash
# End-to-end tests of `prismcad eval` (issues 7 and 9): a batch over a folder that mixes good synthetic
# samples with broken inputs (truncated .npy, NaN grid, empty JSON, STEP without a solid, garbage)
# processes every good input and records each failure with its reason; a run killed midway resumes
# without redoing or duplicating lines; shards (one of them on two worker threads) merge to the same
# table as one run.
# Every input is made here (synthetic samples and hand-written broken files): no data outside the repository.
#   test_eval_cli.sh PRISMCAD_BINARY SOURCE_DIR
set -u
BIN="$1"; SRC="$2"
T="$(mktemp -d)"
CHILD=""
trap '[ -n "$CHILD" ] && kill "$CHILD" 2>/dev/null; rm -rf "$T"' EXIT
export OPENBLAS_NUM_THREADS=1
pass=0; fail=0
. "$SRC/tests/common/cli_checks.sh"  # check
lines() { if [ -f "$1" ]; then wc -l <"$1"; else echo 0; fi; }
# keys FILE: the distinct (input, round) pairs of a results file
keys() { sed -E 's/.*"input":"([^"]*)".*"round":([-0-9.e+]*).*/\1 \2/' "$1" | sort -u | wc -l; }  # keys are written sorted
line_of() { grep -F "\"input\":\"$1\"" "$2"; }  # line_of INPUT FILE
has() { grep -q -- "$2" <<<"$1" || { echo "lacks '$2': $1"; return 1; }; }
quality() { sed "/Time per solid/,\$d" "$1"; }  # the table without its (measured) timing section

# Four held-out synthetic samples (test seed), each with its own rounding radius.
"$BIN" synth -n 4 --seed 2000001 --threads 0 -o "$T/set" >/dev/null 2>"$T/synth.err" || { cat "$T/synth.err"; exit 1; }
check "four samples" test "$(ls -d "$T"/set/sample_* | wc -l)" -eq 4

# --- fault injection: good samples mixed with broken files --------------------------------------------
M="$T/mix"
mkdir -p "$M"
cp -r "$T/set/sample_000000" "$T/set/sample_000001" "$T/set/sample_000002" "$M/"
GOOD="$T/set/sample_000000/input.npy"
head -c 5000 "$GOOD" >"$M/truncated.npy"
cp "$GOOD" "$M/nan.npy"
printf '\x00\x00\xc0\x7f' | dd of="$M/nan.npy" bs=1 seek=$(( $(stat -c %s "$GOOD") - 4000 )) conv=notrunc status=none
: >"$M/empty.json"
printf 'ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((%s),%s);\nFILE_NAME(%s,%s,(%s),(%s),%s,%s,%s);\nFILE_SCHEMA((%s));\nENDSEC;\nDATA;\n#1=CARTESIAN_POINT(%s,(0.,0.,0.));\nENDSEC;\nEND-ISO-10303-21;\n' \
  "''" "'2;1'" "''" "''" "''" "''" "''" "''" "''" "'AUTOMOTIVE_DESIGN'" "''" >"$M/nosolid.step"
echo "not a grid" >"$M/garbage.stl"
"$BIN" eval "$M" --out "$T/mix.jsonl" --table "$T/mix.md" >"$T/out" 2>"$T/err"
check "batch with broken inputs exits 0" test $? -eq 0
check "one line per input" test "$(lines "$T/mix.jsonl")" -eq 8
for s in sample_000000 sample_000001 sample_000002; do
  l="$(line_of "$M/$s" "$T/mix.jsonl")"
  # scored: the CAD IoU (a pair synthesised from the input, the default, has no decoded voxel model)
  check "$s reconstructed" has "$l" '"cad_iou":[0-9]'
  check "$s not an input failure" bash -c "! grep -q '\"stage\":\"input\"' <<<'$l'"
done
check "truncated npy recorded" has "$(line_of "$M/truncated.npy" "$T/mix.jsonl")" '"error":"[^"]*truncated.npy: truncated data'
check "truncated npy is an input failure" has "$(line_of "$M/truncated.npy" "$T/mix.jsonl")" '"stage":"input"'
check "NaN grid recorded" has "$(line_of "$M/nan.npy" "$T/mix.jsonl")" '"error":".*NaN'
check "empty JSON recorded" has "$(line_of "$M/empty.json" "$T/mix.jsonl")" '"error":".*not JSON'
check "STEP without solid recorded" has "$(line_of "$M/nosolid.step" "$T/mix.jsonl")" '"error":"[^"]*nosolid.step: [^"]*no shape'
check "STEP without solid is an input failure" has "$(line_of "$M/nosolid.step" "$T/mix.jsonl")" '"stage":"input"'
check "garbage recorded" has "$(line_of "$M/garbage.stl" "$T/mix.jsonl")" '"stage":"input"'
check "table printed" grep -q '| all | 8 | 5 |' "$T/out"
check "table file written" cmp -s "$T/out" "$T/mix.md"
# A rerun has nothing to do and adds nothing.
"$BIN" eval "$M" --out "$T/mix.jsonl" >/dev/null 2>"$T/err"
check "rerun skips all" grep -q '8 already in' "$T/err"
check "rerun adds no line" test "$(lines "$T/mix.jsonl")" -eq 8

# --- a killed run resumes ------------------------------------------------------------------------------
R="$T/run.jsonl"
"$BIN" eval "$T/set" --out "$R" -q >/dev/null 2>&1 &
CHILD=$!
for _ in $(seq 1 600); do [ "$(lines "$R")" -ge 1 ] && break; sleep 0.1; done
kill -9 "$CHILD"; wait "$CHILD" 2>/dev/null; CHILD=""
before="$(lines "$R")"
check "killed after some but not all lines" test "$before" -ge 1 -a "$before" -lt 4
head -n "$before" "$R" >"$T/before.jsonl"
printf '{"input":"%s/set/sample_000003","rou' "$T" >>"$R"  # as if killed in the middle of a line
"$BIN" eval "$T/set" --out "$R" >/dev/null 2>"$T/err"
check "resume exits 0" test $? -eq 0
check "resume skipped the finished ones" grep -q "$before already in" "$T/err"
check "resume dropped the partial line" grep -q "dropped a partial last line" "$T/err"
check "four lines after resume" test "$(lines "$R")" -eq 4
check "no duplicate keys" test "$(keys "$R")" -eq 4
check "finished lines kept as they were" cmp -s "$T/before.jsonl" <(head -n "$before" "$R")

# --- shards merge to the table of one run --------------------------------------------------------------
"$BIN" eval "$T/set" --shard 0/2 --out "$T/s0.jsonl" -q >/dev/null 2>&1
"$BIN" eval "$T/set" --shard 1/2 --jobs 2 --out "$T/s1.jsonl" -q >/dev/null 2>&1  # two workers
check "shard 0 has every other input" test "$(lines "$T/s0.jsonl")" -eq 2
check "shard 1 has the rest" test "$(lines "$T/s1.jsonl")" -eq 2
"$BIN" eval --merge "$T/s1.jsonl" "$T/s0.jsonl" >"$T/merged.md" 2>"$T/err"
check "merge exits 0" test $? -eq 0
"$BIN" eval --merge "$R" >"$T/one.md" 2>/dev/null
check "merged shards give the one-run table" cmp -s <(quality "$T/merged.md") <(quality "$T/one.md")
"$BIN" eval --merge "$T/s0.jsonl" "$T/s0.jsonl" "$T/s1.jsonl" >"$T/dup.md" 2>/dev/null
check "duplicates do not count twice" cmp -s <(quality "$T/dup.md") <(quality "$T/one.md")
"$BIN" eval --merge "$T/missing.jsonl" >/dev/null 2>"$T/err"
check "missing merge file is an error" test $? -eq 2
check "bad shard is an error" bash -c "'$BIN' eval '$T/set' --shard 2/2 --out '$T/x.jsonl' >/dev/null 2>&1; test \$? -eq 2"

# --rotate: the lug fixture turned by seed 4, aligned back and scored turned; a sample cannot be turned.
LUG="$SRC/tests/data/cad_json/deepcad_lug.json"
ONE="$(ls -d "$T"/set/sample_* | head -n 1)"
"$BIN" eval "$LUG" --round 0 --out "$T/plain.jsonl" -q >/dev/null 2>&1
"$BIN" eval "$LUG" "$ONE" --round 0 --rotate 4 --out "$T/turned.jsonl" -q >/dev/null 2>"$T/err"
check "turned run exits 0" test $? -eq 0
check "turned lines carry the seed and the rotation" has "$(line_of "$LUG" "$T/turned.jsonl")" '"rotate":4'
check "turned line has the frame's error" has "$(line_of "$LUG" "$T/turned.jsonl")" '"align_error":[0-9]'
check "turned lug is scored exactly" has "$(line_of "$LUG" "$T/turned.jsonl")" '"exact_iou":0\.[0-9]'
check "a turned sample is an input failure" has "$(line_of "$ONE" "$T/turned.jsonl")" '"error":"[^"]*--rotate needs a part with a surface'
"$BIN" eval --merge "$T/plain.jsonl" "$T/turned.jsonl" > "$T/out" 2>&1
check "merge pairs turned with unturned" grep -q '^| 4 | 2 | 1 |' "$T/out"
check "turned and unturned groups" grep -q '| turned (--rotate) |' "$T/out"

echo "eval CLI: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
