#!/usr/bin/env bash
# The FreeCAD round trip (ctest freecad_roundtrip): FreeCAD rebuilds every exported part to the solid
# prismcad built.
#   test_freecad_roundtrip.sh PRISMCAD FREECADCMD SOURCE_DIR
# Parts, all from the repository:
#   * the bundled samples (assets/samples/*.npy) and PRISMCAD_ROUNDTRIP_SYNTH (default 34) held-out
#     synthetic parts (`prismcad synth --seed 2000001`, generated here), each through
#     `prismcad reconstruct IN -o OUT.step --freecad OUT.py` (two at a time);
#   * the rounded bracket sample again with --fillets (its script ends in a Part::Fillet);
#   * the models of tests/data/freecad/*.json, which need the loop repair, through
#     `prismcad build MODEL.json -o OUT.step --freecad OUT.py` (each must report a repair);
#   * the free-form polygon sketches of tests/data/freecad/polygon/*.json (straight edges; arcs),
#     built the same way with no repair.
# Then one freecadcmd process runs tests/cad/freecad_roundtrip.py on all of them (sketches solve, IoU
# with the STEP solid >= 0.999, a named dimension edited by +10% stays valid). Fails on any FreeCAD
# mismatch, on a build that fails, and when fewer than 30 parts reach FreeCAD.
set -euo pipefail
PRISMCAD="$1"
FREECADCMD="$2"
SRC="$3"
SYNTH="${PRISMCAD_ROUNDTRIP_SYNTH:-34}"
MIN_PARTS=30
T="$(mktemp -d -t pc_fc_roundtrip.XXXXXX)"
trap 'rm -rf "$T"' EXIT
start=$(date +%s)

"$PRISMCAD" synth -n "$SYNTH" --seed 2000001 --threads 0 -o "$T/synth" >/dev/null
mkdir -p "$T/parts"
inputs=()
for f in "$SRC"/assets/samples/*.npy; do inputs+=("$(basename "$f" .npy)=$f"); done
for d in "$T"/synth/sample_*; do inputs+=("$(basename "$d")=$d/input.npy"); done

# Reconstruct two at a time; a part's outcome goes to parts/NAME.rc.
printf '%s\n' "${inputs[@]}" | xargs -P 2 -I{} bash -c '
  name="${1%%=*}"; in="${1#*=}"
  "$2" reconstruct "$in" -o "$3/$name.step" --freecad "$3/$name.py" --report "$3/$name.report.json" -q \
    >"$3/$name.log" 2>&1
  echo $? >"$3/$name.rc"' _ {} "$PRISMCAD" "$T/parts"

list="$T/parts.tsv"
: >"$list"
not_reconstructed=0
for entry in "${inputs[@]}"; do
  name="${entry%%=*}"
  rc="$(cat "$T/parts/$name.rc")"
  if [ "$rc" = 0 ]; then
    printf '%s\t%s\t%s\n' "$name" "$T/parts/$name.py" "$T/parts/$name.step" >>"$list"
  else
    # No valid solid from this input (exit 3): nothing for FreeCAD to rebuild; said, not counted.
    echo "not reconstructed (exit $rc): $name: $(tail -n 3 "$T/parts/$name.log" | tr '\n' ' ')"
    not_reconstructed=$((not_reconstructed + 1))
    if [ "$rc" != 3 ]; then echo "FAIL: prismcad reconstruct $name exited $rc"; exit 1; fi
  fi
done

for model in "$SRC"/tests/data/freecad/*.json; do
  name="model_$(basename "$model" .json)"
  if ! "$PRISMCAD" build "$model" -o "$T/parts/$name.step" --freecad "$T/parts/$name.py" >"$T/parts/$name.log" 2>&1; then
    echo "FAIL: prismcad build $model:"; cat "$T/parts/$name.log"; exit 1
  fi
  if ! grep -q '^repair: ' "$T/parts/$name.log"; then
    echo "FAIL: $model was meant to need the loop repair, but built without one"; cat "$T/parts/$name.log"; exit 1
  fi
  grep '^repair: ' "$T/parts/$name.log" | sed "s/^/$name: /"
  printf '%s\t%s\t%s\n' "$name" "$T/parts/$name.py" "$T/parts/$name.step" >>"$list"
done

# Free-form polygon sketches (tests/data/freecad/polygon): built as they are, no repair.
for model in "$SRC"/tests/data/freecad/polygon/*.json; do
  name="model_$(basename "$model" .json)"
  if ! "$PRISMCAD" build "$model" -o "$T/parts/$name.step" --freecad "$T/parts/$name.py" >"$T/parts/$name.log" 2>&1; then
    echo "FAIL: prismcad build $model:"; cat "$T/parts/$name.log"; exit 1
  fi
  printf '%s\t%s\t%s\n' "$name" "$T/parts/$name.py" "$T/parts/$name.step" >>"$list"
done

# The rounded bracket again with --fillets: the script's Part::Fillet must find the same edges and
# rebuild the filleted solid.
name="bracket_fillets"
if ! "$PRISMCAD" reconstruct "$SRC/assets/samples/bracket.npy" -o "$T/parts/$name.step" --freecad "$T/parts/$name.py" \
    --report "$T/parts/$name.json" --fillets -q >"$T/parts/$name.log" 2>&1; then
  echo "FAIL: prismcad reconstruct --fillets bracket:"; cat "$T/parts/$name.log"; exit 1
fi
if ! grep -q "Part::Fillet" "$T/parts/$name.py"; then
  echo "FAIL: the rounded bracket's script has no fillet (report: $(grep -A9 '"fillets"' "$T/parts/$name.json" | tr -s ' \n' ' '))"; exit 1
fi
printf '%s\t%s\t%s\n' "$name" "$T/parts/$name.py" "$T/parts/$name.step" >>"$list"

# Which parts the repair changed (the reconstructions' reports list their repairs).
grep -l 'shrunk\|dropped\|concentric' "$T"/parts/*.report.json 2>/dev/null | sed 's|.*/||; s|\.report\.json$||; s|^|repaired in reconstruction: |' || true

parts=$(wc -l <"$list")
echo "$parts parts for FreeCAD ($not_reconstructed inputs gave no solid), prepared in $(( $(date +%s) - start )) s"
if [ "$parts" -lt "$MIN_PARTS" ]; then echo "FAIL: only $parts parts reach FreeCAD, at least $MIN_PARTS wanted"; exit 1; fi

# freecadcmd takes the script as its argument (further arguments would be opened as files): the list
# goes in the environment. The checker's exit status is the test's.
set +e
# FreeCAD's recompute progress has no newline: the checker's lines are cut out of it.
(cd "$T" && PRISMCAD_ROUNDTRIP_LIST="$list" "$FREECADCMD" "$SRC/tests/cad/freecad_roundtrip.py" 2>&1) >"$T/freecad.log"
rc=$?
grep -oE '(PASS|FAIL) [^ ]+: .*|prismcad roundtrip: .*|Traceback.*|[A-Za-z]*Error: .*' "$T/freecad.log" || true
set -e
if ! grep -q '^prismcad roundtrip: .* parts' "$T/freecad.log"; then
  echo "FAIL: the FreeCAD checker printed no summary (exit $rc):"; tail -n 30 "$T/freecad.log"; exit 1
fi

# The checker must be able to fail: a script checked against another part's STEP file is a mismatch.
control="$T/control.tsv"
first="$(sed -n 1p "$list")"
second="$(sed -n 2p "$list")"
printf 'control_%s\t%s\t%s\n' "$(cut -f1 <<<"$first")" "$(cut -f2 <<<"$first")" "$(cut -f3 <<<"$second")" >"$control"
set +e
(cd "$T" && PRISMCAD_ROUNDTRIP_LIST="$control" "$FREECADCMD" "$SRC/tests/cad/freecad_roundtrip.py" 2>&1) >"$T/control.log"
control_rc=$?
set -e
if [ "$control_rc" != 1 ] || ! grep -q 'FAIL control_' "$T/control.log"; then
  echo "FAIL: the checker passed a script against another part's STEP file (exit $control_rc):"; tail -n 5 "$T/control.log"; exit 1
fi
echo "control: $(grep -oE 'FAIL control_[^ ]+: [^(]*' "$T/control.log")(as it must)"
echo "total $(( $(date +%s) - start )) s"
exit "$rc"
