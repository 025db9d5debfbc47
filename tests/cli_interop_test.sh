#!/usr/bin/env bash
# The CLI's interop options on generated samples (no files needed): output formats by extension,
# pipes (`-`), --skip/--keep, exact 8-bit colours by default, --colors-uchar, and the errors of
# each (a distinct exit code, no output file left behind).
# Usage: cli_interop_test.sh SALIENT
set -uo pipefail
SALIENT=$1
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fails=0 passes=0
expect() {  # expect "what" command...
  local what=$1
  shift
  if "$@"; then passes=$((passes + 1)); else echo "FAIL: $what"; fails=$((fails + 1)); fi
}

"$SALIENT" sample --kind painted --vertices 3000 -o "$WORK/painted.ply" --ascii -q
"$SALIENT" sample --kind scalar --vertices 3000 -o "$WORK/scalar.ply" -q
"$SALIENT" encode "$WORK/painted.ply" -o "$WORK/painted.spm" -q

# ---- pipes: encode, decode and info read standard input; encode and decode write standard output
"$SALIENT" encode - -o - -q < "$WORK/painted.ply" > "$WORK/piped.spm"
expect "encode from stdin to stdout gives the same stream as from and to files" cmp -s "$WORK/piped.spm" "$WORK/painted.spm"
"$SALIENT" decode "$WORK/painted.spm" -o "$WORK/full.obj" -q
"$SALIENT" decode - -o - --format obj -q < "$WORK/painted.spm" > "$WORK/piped.obj"
expect "decode from stdin to stdout (--format obj) gives the same OBJ as from and to files" cmp -s "$WORK/piped.obj" "$WORK/full.obj"
"$SALIENT" decode - -o - -q < "$WORK/painted.spm" > "$WORK/piped.ply"
expect "decode to stdout writes PLY without --format" test "$(head -c 3 "$WORK/piped.ply")" = "ply"
"$SALIENT" decode "$WORK/painted.spm" -o - > "$WORK/stdout.ply" 2> "$WORK/stdout.err"
expect "with -o -, the summary goes to stderr, not into the mesh" grep -q '^decoded' "$WORK/stdout.err"
expect "with -o -, stdout holds only the mesh" cmp -s "$WORK/stdout.ply" "$WORK/piped.ply"
"$SALIENT" info - < "$WORK/painted.spm" > "$WORK/info.out"
expect "info reads stdin" grep -q '^vertex_count' "$WORK/info.out"

# ---- output formats by extension, and errors
for ext in ply obj gltf glb vtp vtk; do
  "$SALIENT" decode "$WORK/painted.spm" -o "$WORK/out.$ext" --bpv 3 -q
  expect "decode -o out.$ext exits 0 and writes a file" test -s "$WORK/out.$ext"
done
expect "out.glb starts with the glTF magic" test "$(head -c 4 "$WORK/out.glb")" = "glTF"
expect "out.vtp is VTK XML PolyData" grep -q 'type="PolyData"' "$WORK/out.vtp"
"$SALIENT" decode "$WORK/painted.spm" -o "$WORK/out.xyz" 2> "$WORK/ext.err"
rc=$?
expect "an unknown output extension is an invalid argument (exit 2, got $rc)" test "$rc" -eq 2
expect "... and writes nothing" test ! -e "$WORK/out.xyz"
expect "... and says which extensions there are" grep -q '.glb' "$WORK/ext.err"
"$SALIENT" decode "$WORK/painted.spm" -o "$WORK/out.xyz" --format vtk -q
expect "--format overrides the extension" grep -q '^# vtk DataFile' "$WORK/out.xyz"
"$SALIENT" convert "$WORK/scalar.ply" -o "$WORK/scalar.obj" 2> "$WORK/obj.err" > /dev/null
expect "convert to OBJ notes the attribute OBJ cannot hold" grep -q "note: .*'temperature'" "$WORK/obj.err"

# ---- --skip / --keep
"$SALIENT" encode "$WORK/painted.ply" -o "$WORK/skip.spm" --skip COLOR 2> "$WORK/skip.err" > /dev/null
expect "--skip COLOR notes what it left out" grep -q 'left out of the stream: red, green, blue' "$WORK/skip.err"
"$SALIENT" info "$WORK/skip.spm" > "$WORK/skip.info"
expect "--skip COLOR: the stream has no colour" bash -c "! grep -q 'color(' '$WORK/skip.info'"
"$SALIENT" encode "$WORK/painted.ply" -o "$WORK/keep.spm" --keep red,green,blue -q
"$SALIENT" info "$WORK/keep.spm" > "$WORK/keep.info"
expect "--keep red,green,blue: the stream has the colour" grep -q 'color(red,green,blue)' "$WORK/keep.info"
"$SALIENT" encode "$WORK/scalar.ply" -o "$WORK/generic.spm" --skip GENERIC -q
"$SALIENT" info "$WORK/generic.spm" > "$WORK/generic.info"
expect "--skip GENERIC drops the scalar" bash -c "! grep -q 'scalar(temperature)' '$WORK/generic.info'"
printf 'NOFF\n4 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n1 1 0 0 0 1\n3 0 1 2\n3 1 3 2\n' > "$WORK/normals.off"
"$SALIENT" encode "$WORK/normals.off" -o "$WORK/normals.spm" -q
"$SALIENT" info "$WORK/normals.spm" > "$WORK/normals.info"
expect "a NOFF mesh's stream has its normals" grep -q 'normal(nx,ny,nz)' "$WORK/normals.info"
"$SALIENT" encode "$WORK/normals.off" -o "$WORK/nonormals.spm" --skip NORMAL -q
"$SALIENT" info "$WORK/nonormals.spm" > "$WORK/nonormals.info"
expect "--skip NORMAL: the stream has no normals" bash -c "! grep -q 'nx' '$WORK/nonormals.info'"
"$SALIENT" encode "$WORK/painted.ply" -o "$WORK/bad.spm" --skip bogus 2> "$WORK/bad.err"
rc=$?
expect "--skip of an attribute the input lacks is an invalid argument (exit 2, got $rc)" test "$rc" -eq 2
expect "... and writes nothing" test ! -e "$WORK/bad.spm"
"$SALIENT" encode "$WORK/painted.ply" -o "$WORK/bad.spm" --skip red --keep green 2> /dev/null
rc=$?
expect "--skip with --keep is a usage error (exit 1, got $rc)" test "$rc" -eq 1

# ---- 8-bit colours come back exactly by default: the full decode's colours, as a multiset,
# are the input's (each vertex keeps its own colour); with --color luv they are not.
colours() {  # the red green blue columns of an ASCII PLY's vertices, sorted
  awk '/^element vertex/ {n = $3} /^property/ && !f {p++; if ($3 == "red") r = p} /^end_header/ {f = 1; next}
       f && n > 0 {print $(r) " " $(r + 1) " " $(r + 2); n--}' "$1" | sort
}
"$SALIENT" decode "$WORK/painted.spm" -o "$WORK/full_ascii.ply" --ascii -q
expect "default encode: decoded colours are the input's exactly" \
  cmp -s <(colours "$WORK/painted.ply") <(colours "$WORK/full_ascii.ply")
"$SALIENT" encode "$WORK/painted.ply" -o "$WORK/luv.spm" --color luv -q
"$SALIENT" decode "$WORK/luv.spm" -o "$WORK/luv_ascii.ply" --ascii -q
colours "$WORK/painted.ply" > "$WORK/in_colours"
colours "$WORK/luv_ascii.ply" > "$WORK/luv_colours"
expect "--color luv: decoded colours are not all the input's" bash -c "! cmp -s '$WORK/in_colours' '$WORK/luv_colours'"

# ---- colours keep their type; --colors-uchar writes them as uchar
printf 'COFF\n3 1 0\n0 0 0 0.25 0.5 1 1\n1 0 0 1 0 0 1\n0 1 0 0 1 0 1\n3 0 1 2\n' > "$WORK/float.off"
"$SALIENT" encode "$WORK/float.off" -o "$WORK/float.spm" 2> "$WORK/float.err" > /dev/null
"$SALIENT" decode "$WORK/float.spm" -o "$WORK/float.ply" --ascii -q
expect "float colours stay float" grep -q '^property float red' "$WORK/float.ply"
"$SALIENT" decode "$WORK/float.spm" -o "$WORK/uchar.ply" --ascii --colors-uchar -q
expect "--colors-uchar writes uchar colours" grep -q '^property uchar red' "$WORK/uchar.ply"
expect "--colors-uchar maps 0.25, 0.5, 1 to 64 128 255" grep -q ' 64 128 255' "$WORK/uchar.ply"

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
