#!/usr/bin/env bash
# End-to-end tests of the prismcad command line: real files in, real files out, exit codes, messages,
# and no output file left behind by a failing command.
#   test_cli.sh PRISMCAD_BINARY SOURCE_DIR
# With PRISMCAD_EXTERNAL_DATA naming a folder of third-party samples, the CAx-IF plate
# step/bug3883_xr2-ct-214_plate.stp is read too (optional; said so when missing).
set -u
BIN="$1"; SRC="$2"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
pass=0; fail=0

. "$SRC/tests/common/cli_checks.sh"  # check, run, out_has, err_has, no_file, only_files

SAMPLE="$SRC/assets/samples/bracket.npy"
PLATE="$SRC/tests/data/step/plate_holes.step"  # 180 x 150 x 20 mm, five holes (tests/data/step/README.md)
FUSION="$SRC/tests/data/step/fusion_style_unset_rendering.step"

# info
check "info on the sample" run 0 info "$SAMPLE"
check "info says npy" out_has "format:          npy"
check "info dims" out_has "dims:            64 x 64 x 64"
check "info inside fraction" out_has "inside fraction: 0.1"
check "info on STEP" run 0 info "$PLATE"
check "info STEP closed" out_has "closed"
check "info STEP volume" out_has "solid volume:    489735"
check "info STEP no warning" bash -c "! grep -q warning '$T/out'"
# Fusion 360's unset rendering methods: the solid loads, info says what was skipped.
check "info on Fusion-style STEP" run 0 info "$FUSION"
check "Fusion-style STEP volume" out_has "solid volume:    21989.4"
check "Fusion-style STEP skipped" out_has "warning:         skipped 2 entities that no solid uses (they failed to load): SURFACE_STYLE_RENDERING_WITH_PROPERTIES #[0-9]*, #[0-9]* (Parameter #1 (surface_style_rendering.rendering_method) is not enumeration)"
check "voxelize Fusion-style STEP" run 0 voxelize "$FUSION" -o "$T/fusion.npy" --res 32
check "voxelize warns of the skipped entities" err_has "prismcad: warning: $FUSION: skipped 2 entities that no solid uses"
EXT_PLATE="${PRISMCAD_EXTERNAL_DATA:-}/step/bug3883_xr2-ct-214_plate.stp"
if [ -n "${PRISMCAD_EXTERNAL_DATA:-}" ] && [ -f "$EXT_PLATE" ]; then
  check "info on the CAx-IF plate" run 0 info "$EXT_PLATE"
  check "CAx-IF plate closed" out_has "closed"
  check "CAx-IF plate volume" out_has "solid volume:    530575"
else
  echo "optional: set PRISMCAD_EXTERNAL_DATA to a folder holding step/bug3883_xr2-ct-214_plate.stp to read the CAx-IF plate"
fi
# info on untidy meshes (tests/data/mesh/README.md): topology after merging coincident vertices, the
# voxelized volume, and warnings that say what is wrong
MESHES="$SRC/tests/data/mesh"
check "info on an OBJ with duplicated vertices" run 0 info "$MESHES/dup_vertices_holed_box.obj"
check "info welds duplicates" out_has "128 vertices, 32 distinct positions), closed"
check "info inside volume" out_has "inside volume:   22369.8 (75498 voxels)"
check "info on flipped triangles" run 0 info "$MESHES/flipped_l_bracket.stl"
check "info flags the signed volume" out_has "(not meaningful: some triangles are flipped)"
check "info warns about flipped triangles" out_has "warning:         21 edges join triangles of opposite orientation"
check "info on a non-manifold edge" run 0 info "$MESHES/nonmanifold_edge.stl"
check "info says watertight" out_has "watertight (each edge used an even number of times)"
check "info on an open sheet" run 2 info "$MESHES/quad_negative.obj"
check "open sheet: nothing inside" err_has "voxelizing gave a grid with nothing inside"

# mesh: marching cubes to each format, round trip through info
for ext in stl ply obj; do
  check "mesh to $ext" run 0 mesh "$SAMPLE" -o "$T/b.$ext"
  check "mesh $ext exists" test -s "$T/b.$ext"
  check "info on $ext" run 0 info "$T/b.$ext"
  check "$ext mesh closed" out_has "closed"
done

# voxelize: canonical frame and explicit bounds; a voxelized mesh lines up with the grid it came from
check "voxelize STEP" run 0 voxelize "$PLATE" -o "$T/plate.npy" --res 48
check "voxelize STEP sidecar" test -s "$T/plate.json"
check "voxelized STEP info" run 0 info "$T/plate.npy"
check "voxelized STEP dims" out_has "dims:            48 x 48 x 48"
check "voxelize bounds" run 0 voxelize "$T/b.stl" -o "$T/b2.npy" --bounds 0,0,0,64,64,64
check "bare frame: no sidecar" no_file "$T/b2.json"
check "voxelized mesh info" run 0 info "$T/b2.npy"
check "same inside bounds as the sample" out_has "inside bounds:   \[6, 14, 8\] .. \[58, 50, 42\]"

# round, to each grid format
for ext in npy vti binvox; do
  check "round to $ext" run 0 round "$SAMPLE" -r 1.6 -o "$T/r.$ext"
  check "info on rounded $ext" run 0 info "$T/r.$ext"
done

# errors: exit 2, message names the file and the problem, nothing written
check "missing file" run 2 info "$T/none.npy"
check "missing file named" err_has "$T/none.npy: no such file"
printf 'garbage that is no model' > "$T/garbage.bin"
check "unknown content" run 2 mesh "$T/garbage.bin" -o "$T/g.stl"
check "unknown content named" err_has "garbage.bin: not a supported model file"
check "no mesh output on error" no_file "$T/g.stl"
check "voxelize a grid" run 2 voxelize "$SAMPLE" -o "$T/v.npy"
check "voxelize a grid says why" err_has "voxel grid already"
check "no voxelize output" no_file "$T/v.npy"
check "rounding that removes everything" run 2 round "$SAMPLE" -r 30 -o "$T/gone.npy"
check "rounding error names the input" err_has "bracket.npy rounded by"
check "no rounded output" no_file "$T/gone.npy"
check "unwritable output" run 2 mesh "$SAMPLE" -o "$T/no/such/dir/x.stl"
check "unwritable output named" err_has "$T/no/such/dir/x.stl"
check "bad bounds" run 2 voxelize "$T/b.stl" -o "$T/bb.npy" --bounds 1,2,3
check "bad bounds says why" err_has "six numbers"
check "unknown extension" run 2 round "$SAMPLE" -r 1 -o "$T/r.xyz"
check "unknown extension named" err_has "r.xyz"
mkdir -p "$T/clean"
check "failed write leaves directory clean" run 2 round "$SAMPLE" -r 30 -o "$T/clean/x.npy"
check "clean directory" only_files "$T/clean" 0

# heads with the shipped weights: every (head, orientation) pair, best first
if [ -f "$SRC/assets/weights/extrusion_net.pt" ]; then
  check "heads on the sample" run 0 heads "$SAMPLE" --top 3 --json "$T/heads.json" --orientations 3
  check "heads table" out_has "rank  recipe"
  check "heads json lists 18 x 3 pairs" test "$(grep -c '"recipe"' "$T/heads.json")" -eq 54
  check "heads ranked by IoU" run 0 heads "$SAMPLE" --top 3 --orientations 3 --rank iou
  check "heads by IoU lists the pairs" out_has "rank  recipe"
fi
check "heads without weights" run 2 heads "$SAMPLE" --weights "$T/none.pt"
check "heads names the weights" err_has "none.pt: no network weights"
check "heads bad orientation set" run 2 heads "$SAMPLE" --weights "$T/none.pt" --orientations 5
check "heads says why" err_has "orientation set '5'"
check "heads bad ranking" run 2 heads "$SAMPLE" --rank loss
check "heads names the ranking" err_has "ranking criterion 'loss'"

# reconstruct: the whole pipeline with the shipped weights, index and templates
if [ -f "$SRC/assets/weights/profile_ae.pt" ] && [ -f "$SRC/assets/templates/retrieval_index.bin" ]; then
  check "reconstruct the sample" run 0 reconstruct "$SAMPLE" -o "$T/rec.step" --json "$T/rec.json" --freecad "$T/rec.py" --report "$T/rec_report.json" -q
  check "reconstruct says valid" out_has "valid"
  check "reconstruct STEP" test -s "$T/rec.step"
  check "reconstruct report names the chosen pair" grep -q '"chosen"' "$T/rec_report.json"
  check "reconstruct FreeCAD script" grep -q "Sketcher" "$T/rec.py"
  check "reconstructed model builds again" run 0 build "$T/rec.json" -o "$T/rebuilt.step"
  check "reconstruct with a head override" run 0 reconstruct "$SAMPLE" -o "$T/recA.step" --head A --orientation 0 --report "$T/recA.json" -q
  check "override honoured" grep -q '"recipe": "A"' "$T/recA.json"
  check "reconstruct missing index" run 2 reconstruct "$SAMPLE" -o "$T/recX.step" --index "$T/none.bin"
  check "missing index named" err_has "none.bin: missing"
  check "no STEP without an index" no_file "$T/recX.step"
  check "reconstruct unreadable input" run 2 reconstruct "$T/none.npy" -o "$T/recY.step"
  check "no STEP for an unreadable input" no_file "$T/recY.step"
  check "reconstruct a STEP plate (alignment auto)" run 0 reconstruct "$PLATE" -o "$T/plate.step" --report "$T/plate_report.json" -q
  check "report gives the alignment" grep -q '"alignment"' "$T/plate_report.json"
  check "an axis-aligned plate is not turned" grep -q '"rotated": false' "$T/plate_report.json"
  check "report gives the agreeing share" grep -q '"agreeing_share"' "$T/plate_report.json"
  # A given rotation (axis-angle) turns the plate before voxelizing; the outputs come back in its pose.
  check "reconstruct with a given rotation" run 0 reconstruct "$PLATE" -o "$T/plate_r.step" --align 0,0,1,30 --json "$T/plate_r.json" --report "$T/plate_r_report.json" -q
  check "a given rotation is applied" grep -q '"rotated": true' "$T/plate_r_report.json"
  check "the model JSON carries the rotation" grep -q '"rotation"' "$T/plate_r.json"
  check "a rotated model builds again" run 0 build "$T/plate_r.json" -o "$T/plate_r_rebuilt.step"
  # Voxel grids keep their frame by default and are aligned only for an explicit --align: a rotation
  # resamples the grid turned, auto finds the (here: the grid's own) frame on its surface.
  check "a grid keeps its frame by default" run 0 reconstruct "$SAMPLE" -o "$T/recD.step" --report "$T/recD.json" -q
  check "default grid alignment is none" grep -q '"mode": "none"' "$T/recD.json"
  check "a rotation for a voxel grid" run 0 reconstruct "$SAMPLE" -o "$T/recR.step" --align 0,0,1,30 --report "$T/recR.json" -q
  check "the grid is turned" grep -q '"rotated": true' "$T/recR.json"
  check "--align auto on a grid" run 0 reconstruct "$SAMPLE" -o "$T/recA.step" --align auto --report "$T/recA.json" -q
  check "grid frame found from its surface" grep -q '"method": "normals"' "$T/recA.json"
  # Thin parts (issue 20): a sheet 0.48 voxels thick at 64³ as STL, and the DeepCAD thin plate (0.6 voxels,
  # a hole) as a STEP that OCCT writes (prismcad import --step): the fine input gives them a 64³ grid.
  THIN_STL="$SRC/tests/data/mesh/thin_sheet.stl"
  check "reconstruct a sheet thinner than a voxel" run 0 reconstruct "$THIN_STL" -o "$T/sheet.step" --report "$T/sheet_report.json"
  check "the sheet gives a valid solid" out_has "valid"
  check "the sheet is said to be thin" err_has "thin part (nothing is inside at 64³)"
  check "the report says thin" grep -q '"thin": true' "$T/sheet_report.json"
  check "the sheet's STEP" test -s "$T/sheet.step"
  check "the sheet's STEP reads back" run 0 info "$T/sheet.step"
  check "without the fine input the sheet has nothing inside" run 2 reconstruct "$THIN_STL" -o "$T/sheet0.step" --fine 0
  check "nothing inside said" err_has "nothing inside"
  check "no STEP without the fine input" no_file "$T/sheet0.step"
  check "a fine resolution not a multiple of 64" run 2 reconstruct "$THIN_STL" -o "$T/sheetX.step" --fine 100
  check "fine resolution error" err_has "multiple of 64"
  check "unknown thin grid" run 2 reconstruct "$THIN_STL" -o "$T/sheetX.step" --thin-grid thick
  check "no STEP for bad fine options" no_file "$T/sheetX.step"
  check "import the DeepCAD thin plate as STEP" run 0 import deepcad "$SRC/tests/data/cad_json/deepcad_thin_plate.json" -o "$T/thin_plate.npy" --step "$T/thin_plate.step"
  check "reconstruct the thin plate STEP" run 0 reconstruct "$T/thin_plate.step" -o "$T/thin_plate_rec.step" --thin-grid offset --report "$T/thin_plate_report.json" -q
  check "the thin plate gives a valid solid" out_has "valid"
  check "the thin plate report says thin" grep -q '"thin": true' "$T/thin_plate_report.json"
  check "templates index of one template" run 0 templates index --only circle -o "$T/idx.bin"
  check "index written" test -s "$T/idx.bin"
  check "index with an unknown template" run 2 templates index --only nosuchshape -o "$T/idx2.bin"
  check "unknown template named" err_has "nosuchshape"
  check "bench2d" run 0 bench2d --n 3 --sdf-only --json "$T/b2d.json"
  check "bench2d prints the fit IoU" out_has "fit IoU"
  check "bench2d refuses the training seed" run 2 bench2d --n 3 --seed 1
fi
check "reconstruct bad head" run 2 reconstruct "$SAMPLE" -o "$T/recZ.step" --head Z
check "bad head says why" err_has "recipe id A-R"
check "reconstruct bad align" run 2 reconstruct "$SAMPLE" -o "$T/recZ.step" --align sideways
check "bad align says why" err_has "axis-angle"
check "orientation needs head" run 2 reconstruct "$SAMPLE" -o "$T/recZ.step" --orientation 3
check "no STEP after usage errors" no_file "$T/recZ.step"

# usage errors: exit 1
check "missing required option" run 1 mesh "$SAMPLE"
check "unknown subcommand option" run 1 info "$SAMPLE" --bogus
check "radius out of range" run 1 round "$SAMPLE" -r -3 -o "$T/x.npy"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
