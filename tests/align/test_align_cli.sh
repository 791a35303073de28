#!/usr/bin/env bash
# End-to-end test of `prismcad align`: a box turned by 25° about z (written here as ASCII STL) comes
# back with the 25° turn undone; the STEP plate and the voxel sample are already aligned; JSON output;
# exit code 2 and no JSON file for an unreadable input.
#   test_align_cli.sh PRISMCAD_BINARY SOURCE_DIR
set -u
BIN="$1"; SRC="$2"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
. "$SRC/tests/common/cli_checks.sh"  # check, run, out_has, err_has

# A 30 x 20 x 10 box turned by 25° about z, 12 outward triangles.
awk 'BEGIN {
  a = 25 * atan2(0, -1) / 180; c = cos(a); s = sin(a)
  split("0 2 3 1 4 5 7 6 0 1 5 4 2 6 7 3 0 4 6 2 1 3 7 5", q, " ")
  print "solid turned"
  for (f = 0; f < 6; f++) for (t = 0; t < 2; t++) {
    k[0] = q[4 * f + 1]; k[1] = q[4 * f + 2 + t]; k[2] = q[4 * f + 3 + t]
    print " facet normal 0 0 0"; print "  outer loop"
    for (i = 0; i < 3; i++) {
      x = (k[i] % 2) ? 30 : 0; y = (int(k[i] / 2) % 2) ? 20 : 0; z = (int(k[i] / 4) % 2) ? 10 : 0
      printf "   vertex %.12f %.12f %.12f\n", c * x - s * y, s * x + c * y, z
    }
    print "  endloop"; print " endfacet"
  }
  print "endsolid turned"
}' > "$T/turned.stl"

check "align a turned box" run 0 align "$T/turned.stl" --json "$T/frame.json"
check "method normals" out_has "method:          normals (3 axes from the part)"
check "the 25° turn" out_has "angle:           25.0000 degrees"
check "all the area agrees" out_has "agreeing area:   100.00%"
check "json written" test -s "$T/frame.json"
check "json angle" grep -Eq '"angle_degrees": (24\.99999|25\.00000)' "$T/frame.json"
check "json method" grep -q '"method": "normals"' "$T/frame.json"

check "align the STEP plate" run 0 align "$SRC/tests/data/step/plate_holes.step"
check "STEP plate is aligned" out_has "angle:           0.0000 degrees"
check "align the voxel sample" run 0 align "$SRC/assets/samples/bracket.npy"
check "voxel sample by normals" out_has "method:          normals"

check "missing file" run 2 align "$T/missing.stl" --json "$T/missing.json"
check "missing file named" err_has "missing.stl"
check "no json for a failure" test ! -e "$T/missing.json"
check "empty file" run 2 align "$SRC/tests/data/mesh/empty.stl"
check "no file given" run 1 align

# scripts/scan_like.py (the README's scan-like example): the STEP plate's 128³ marching cubes, turned
# 25° about z, jittered by 0.5 % of its size, 2 % of the triangles removed; the frame found undoes the turn.
check "voxelize the plate at 128" run 0 voxelize "$SRC/tests/data/step/plate_holes.step" -o "$T/plate128.npy" --res 128
check "marching cubes" run 0 mesh "$T/plate128.npy" -o "$T/plate128.stl"
check "scan-like copy" sh -c "python3 '$SRC/scripts/scan_like.py' '$T/plate128.stl' -o '$T/scan.stl' --rotate 0,0,1,25 --seed 3 >/dev/null"
python3 "$SRC/scripts/scan_like.py" "$T/plate128.stl" -o "$T/scan.stl" --rotate 0,0,1,25 --seed 3 > "$T/scan.txt"
kept=$(awk '{print $2}' "$T/scan.txt"); all=$(awk '{print $4}' "$T/scan.txt")
check "about 2 % of the triangles removed" awk -v k="$kept" -v n="$all" 'BEGIN { exit !(k < n && k > 0.97 * n) }'
check "the same seed, the same file" sh -c "python3 '$SRC/scripts/scan_like.py' '$T/plate128.stl' -o '$T/scan2.stl' --rotate 0,0,1,25 --seed 3 >/dev/null && cmp -s '$T/scan.stl' '$T/scan2.stl'"
check "align the scan" run 0 align "$T/scan.stl"
check "the 25° turn found in the scan" grep -Eq "angle: +2[45]\.[0-9]+ degrees" "$T/out"
check "bad scan_like input" sh -c "! python3 '$SRC/scripts/scan_like.py' '$T/missing.stl' -o '$T/x.stl' 2>/dev/null"

echo "align cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
