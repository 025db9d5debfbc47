#!/usr/bin/env bash
# Functions are called through expect(), which shellcheck cannot follow.
# shellcheck disable=SC2317
# End-to-end checks of the `salient` CLI: exit codes, one-line errors, no partial output files,
# and a sample -> encode -> decode round trip (full and prefix).
#
# Usage: tests/cli_test.sh path/to/salient
# Run by CTest as "cli_test"; exits non-zero with one FAIL line per failed check.
set -uo pipefail

SALIENT=${1:?usage: cli_test.sh path/to/salient}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/salient_cli_test.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

failures=0
checks=0
pass() { checks=$((checks + 1)); echo "ok   $1"; }
fail() { checks=$((checks + 1)); failures=$((failures + 1)); echo "FAIL $1"; }
expect() {  # expect DESCRIPTION CONDITION...
  local what=$1; shift
  if "$@"; then pass "$what"; else fail "$what"; fi
}

# run OUT_PREFIX ARGS...: runs salient, stdout/stderr to $WORK/OUT_PREFIX.{out,err}, sets $rc.
rc=0
run() {
  local name=$1; shift
  "$SALIENT" "$@" >"$WORK/$name.out" 2>"$WORK/$name.err"
  rc=$?
}
lines() { wc -l <"$1" | tr -d ' '; }
# Vertex count written in a PLY header ("element vertex N"), binary or ASCII.
ply_vertices() { head -c 4096 "$1" 2>/dev/null | tr -d '\r' | sed -n 's/^element vertex \([0-9][0-9]*\).*/\1/p' | head -n 1; }
# $WORK/out must hold nothing, not even a temporary file; emptied after each check so that one
# failure does not repeat in every later check.
out_is_empty() {
  local found
  found=$(ls -A "$WORK/out")
  rm -rf "${WORK:?}/out" && mkdir -p "$WORK/out"
  [ -z "$found" ]
}
mkdir -p "$WORK/out"

# ---- usage errors are CLI11's: exit 1, one line
run unknown_option encode --no-such-option "$WORK/x.ply" -o "$WORK/out/x.spm"
expect "unknown option exits 1 (got $rc)" test "$rc" -eq 1
expect "unknown option: one line on stderr" test "$(lines "$WORK/unknown_option.err")" -eq 1
expect "unknown option: no output file" out_is_empty

run no_subcommand
expect "no subcommand exits 1 (got $rc)" test "$rc" -eq 1

run bytes_and_bpv decode "$WORK/x.spm" -o "$WORK/out/x.ply" --bytes 10 --bpv 2
expect "--bytes with --bpv exits 1 (got $rc)" test "$rc" -eq 1

run version --version
expect "--version exits 0 (got $rc)" test "$rc" -eq 0

# ---- bad input files: a Status error, distinct non-zero code, one line, no output file
run missing encode "$WORK/does_not_exist.ply" -o "$WORK/out/missing.spm"
rc_missing=$rc
expect "missing input exits non-zero, not 1 (got $rc)" test "$rc" -ne 0 -a "$rc" -ne 1
expect "missing input: one line on stderr" test "$(lines "$WORK/missing.err")" -eq 1
expect "missing input: message starts with 'salient: error:'" grep -q '^salient: error: ' "$WORK/missing.err"
expect "missing input: no output file" out_is_empty

printf 'ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nend_header\n\001\002' \
  >"$WORK/corrupt.ply"
run corrupt_mesh encode "$WORK/corrupt.ply" -o "$WORK/out/corrupt.spm"
rc_corrupt=$rc
expect "corrupt mesh exits non-zero, not 1 (got $rc)" test "$rc" -ne 0 -a "$rc" -ne 1
expect "corrupt mesh: one line on stderr" test "$(lines "$WORK/corrupt_mesh.err")" -eq 1
expect "corrupt mesh: no output file" out_is_empty
expect "missing file and corrupt file exit differently ($rc_missing vs $rc_corrupt)" test "$rc_missing" -ne "$rc_corrupt"

head -c 256 /dev/urandom >"$WORK/garbage.spm"
# Make sure the bytes cannot start with a plausible magic by fixing the first four.
printf 'JUNK' | dd of="$WORK/garbage.spm" bs=1 count=4 conv=notrunc status=none
run garbage_stream decode "$WORK/garbage.spm" -o "$WORK/out/garbage.ply"
expect "garbage stream exits non-zero, not 1 (got $rc)" test "$rc" -ne 0 -a "$rc" -ne 1
expect "garbage stream: one line on stderr" test "$(lines "$WORK/garbage_stream.err")" -eq 1
expect "garbage stream: no output file" out_is_empty

run garbage_info info "$WORK/garbage.spm"
expect "info on garbage exits non-zero, not 1 (got $rc)" test "$rc" -ne 0 -a "$rc" -ne 1

run bad_qp encode "$WORK/corrupt.ply" -o "$WORK/out/bad_qp.spm" --qp 99
expect "--qp 99 exits non-zero, not 1 (got $rc)" test "$rc" -ne 0 -a "$rc" -ne 1
expect "--qp 99: no output file" out_is_empty

# ---- odd files (issue 15): each encodes to a stream that decodes, or is refused with a code
# from README's table and one specific line; none reaches exit 8 (internal error).
mkdir -p "$WORK/odd"
printf 'v inf nan +inf\nv 0 0 0\nv 1 0 0\nf 1 2 3\n' >"$WORK/odd/nonfinite.obj"
printf 'v -1e308 0 0\nv 1e308 0 0\nv 0 1 0\nf 1 2 3\n' >"$WORK/odd/span.obj"
printf 'v 0 0 0\nv 1e39 0 0\nv 0 1e300 0\nf 1 2 3\n' >"$WORK/odd/beyond_float.obj"
printf 'v 0 0 0\nv 1e-320 0 0\nv 0 1e-320 0\nf 1 2 3\n' >"$WORK/odd/subnormal.obj"
printf 'ply\rformat ascii 1.0\relement vertex 3\rproperty float x\rproperty float y\rproperty float z\relement face 1\rproperty list uchar int vertex_indices\rend_header\r0 0 0\r1 0 0\r0 1 0\r3 0 1 2\r' \
  >"$WORK/odd/cr.ply"
printf 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 -1\nvt 0 0\nvt 1 1\nf 1/1/1 2/2/1 3/1/1 4/2/1\nf 1/1/2 3/2/2 2/1/2\n' \
  >"$WORK/odd/corners.obj"
printf 'OFF\n1 0 0\n5 5 5\n' >"$WORK/odd/one_point.off"
: >"$WORK/odd/empty.ply"
printf 'ply\nformat ascii 1.0\nelement vertex 2147483648\nproperty float x\nend_header\n' >"$WORK/odd/claims_2e31.ply"
for f in "$WORK"/odd/*; do
  name=$(basename "$f")
  run "odd_$name" encode "$f" -o "$WORK/out/odd.spm"
  if [ "$rc" -eq 0 ]; then
    run "odd_dec_$name" decode "$WORK/out/odd.spm" -o "$WORK/odd_decoded.ply" --ascii
    expect "$name: the stream decodes (got $rc)" test "$rc" -eq 0
    expect "$name: no infinite or NaN coordinate decoded" test -z "$(grep -Eai '(^| )-?(inf|nan)( |$)' "$WORK/odd_decoded.ply")"
    rm -f "$WORK/out/odd.spm"
  else
    expect "$name: refused with a code of README's table, not 1 or 8 (got $rc)" test "$rc" -ge 2 -a "$rc" -le 7
    expect "$name: one line, naming the file" grep -q "^salient: error: .*$name" "$WORK/odd_$name.err"
    expect "$name: no output file" out_is_empty
  fi
  expect "$name: no internal error" test -z "$(grep -i 'internal error' "$WORK/odd_$name.err")"
done
run odd_nonfinite encode "$WORK/odd/nonfinite.obj" -o "$WORK/out/x.spm"
expect "v inf nan +inf is corrupt data (got $rc)" test "$rc" -eq 3
run odd_span encode "$WORK/odd/span.obj" -o "$WORK/out/x.spm"
expect "a span beyond the largest double is limit exceeded (got $rc)" test "$rc" -eq 6
run odd_cr encode "$WORK/odd/cr.ply" -o "$WORK/out/x.spm"
expect "a PLY header with CR line ends is read (got $rc)" test "$rc" -eq 0
run odd_corners encode "$WORK/odd/corners.obj" -o "$WORK/out/x.spm"
expect "OBJ normals and texture coordinates are kept" grep -q 'normal(nx,ny,nz)' "$WORK/odd_corners.out"
expect "OBJ positions split where corners disagree are noted" grep -q 'split .* OBJ positions' "$WORK/odd_corners.err"
rm -f "$WORK/out/x.spm"

# ---- round trip: sample -> encode -> decode (full and prefix)
run sample sample --kind painted --vertices 5000 -o "$WORK/painted.ply"
expect "sample exits 0 (got $rc)" test "$rc" -eq 0
sample_vertices=$(ply_vertices "$WORK/painted.ply")
expect "sample has vertices ($sample_vertices)" test "${sample_vertices:-0}" -gt 0

run encode encode "$WORK/painted.ply" -o "$WORK/painted.spm" --qp 14
expect "encode exits 0 (got $rc)" test "$rc" -eq 0
expect "encode wrote a stream" test -s "$WORK/painted.spm"
expect "encode codes the colour attributes" grep -q 'color(red,green,blue)' "$WORK/encode.out"
expect "encode prints a summary line and one per property" test "$(lines "$WORK/encode.out")" -eq 2

run draco_style encode -i "$WORK/painted.ply" -o "$WORK/painted_draco.spm" -qp 14 -cl 10
expect "Draco-style flags (-i, -qp, -cl) accepted (got $rc)" test "$rc" -eq 0
expect "Draco-style flags give the same stream" cmp -s "$WORK/painted.spm" "$WORK/painted_draco.spm"

run info info "$WORK/painted.spm"
expect "info exits 0 (got $rc)" test "$rc" -eq 0
for field in format_version position_bits split vertex_count triangle_count origin cube_size header_bytes \
  payload_bytes geometry connectivity orientation total; do
  expect "info prints $field" grep -q "$field" "$WORK/info.out"
done
run info_json info --json "$WORK/painted.spm"
expect "info --json exits 0 (got $rc)" test "$rc" -eq 0
if command -v jq >/dev/null 2>&1; then
  expect "info --json is valid JSON" jq -e . "$WORK/info_json.out" >/dev/null
fi

run decode_full decode "$WORK/painted.spm" -o "$WORK/full.ply"
expect "decode full exits 0 (got $rc)" test "$rc" -eq 0
full_vertices=$(ply_vertices "$WORK/full.ply")
expect "full decode has the sample's $sample_vertices vertices (got ${full_vertices:-none})" \
  test "${full_vertices:--1}" -eq "${sample_vertices:-0}"
expect "full decode says complete" grep -q 'complete' "$WORK/decode_full.out"

run decode_2bpv decode "$WORK/painted.spm" -o "$WORK/bpv2.ply" --bpv 2
expect "decode --bpv 2 exits 0 (got $rc)" test "$rc" -eq 0
bpv2_vertices=$(ply_vertices "$WORK/bpv2.ply")
expect "decode --bpv 2 gives fewer vertices (${bpv2_vertices:-none}) than full (${full_vertices:-none})" \
  test "${bpv2_vertices:-999999999}" -lt "${full_vertices:-0}"

run decode_ascii decode "$WORK/painted.spm" -o "$WORK/ascii.ply" --bpv 4 --ascii
expect "decode --ascii exits 0 (got $rc)" test "$rc" -eq 0
expect "decode --ascii writes ASCII PLY" grep -q '^format ascii' "$WORK/ascii.ply"

head -c 3 "$WORK/painted.spm" >"$WORK/truncated.spm"
run truncated decode "$WORK/truncated.spm" -o "$WORK/out/truncated.ply"
expect "3-byte stream exits non-zero, not 1 (got $rc)" test "$rc" -ne 0 -a "$rc" -ne 1
expect "3-byte stream: one line on stderr" test "$(lines "$WORK/truncated.err")" -eq 1
expect "3-byte stream: no output file" out_is_empty

# ---- the cut driven by curvature (paper §4.3): the encoder's choice, the stream decodes as any
run encode_curv encode "$WORK/painted.ply" -o "$WORK/curv.spm" --split data --drive curvature=2
expect "encode --drive curvature=2 exits 0 (got $rc)" test "$rc" -eq 0
run decode_curv decode "$WORK/curv.spm" -o "$WORK/curv.ply"
expect "decode of a curvature-driven stream exits 0 (got $rc)" test "$rc" -eq 0
curv_vertices=$(ply_vertices "$WORK/curv.ply")
expect "curvature-driven decode has the sample's $sample_vertices vertices (got ${curv_vertices:-none})" \
  test "${curv_vertices:--1}" -eq "${sample_vertices:-0}"
run bad_drive encode "$WORK/painted.ply" -o "$WORK/out/bad_drive.spm" --split data --drive curvature=0
expect "--drive curvature=0 is an invalid argument, exit 2 (got $rc)" test "$rc" -eq 2
expect "--drive curvature=0: no output file" out_is_empty

# ---- the data order's gain and step reach the header; out of range is an invalid argument
run encode_order encode "$WORK/painted.ply" -o "$WORK/order.spm" --split data --order-gain 12 --order-step 8
expect "encode --order-gain 12 --order-step 8 exits 0 (got $rc)" test "$rc" -eq 0
run info_order info "$WORK/order.spm"
expect "info shows order_gain 12" grep -Eq '^order_gain +12$' "$WORK/info_order.out"
expect "info shows order_step 8" grep -Eq '^order_step +8$' "$WORK/info_order.out"
run bad_gain encode "$WORK/painted.ply" -o "$WORK/out/bad_gain.spm" --split data --order-gain 0
expect "--order-gain 0 is an invalid argument, exit 2 (got $rc)" test "$rc" -eq 2
expect "--order-gain 0: no output file" out_is_empty

# ---- --drawn-means reaches the header and changes the colours of a prefix, not its positions
run encode_at_place encode "$WORK/painted.ply" -o "$WORK/at_place.spm" --drawn-means at-place
expect "encode --drawn-means at-place exits 0 (got $rc)" test "$rc" -eq 0
run encode_cell encode "$WORK/painted.ply" -o "$WORK/cell.spm" --drawn-means cell
run info_at_place info "$WORK/at_place.spm"
expect "info shows drawn_means at-place" grep -Eq '^drawn_means +at-place$' "$WORK/info_at_place.out"
run decode_at_place decode "$WORK/at_place.spm" -o "$WORK/at_place.obj" --bytes 3000
run decode_cell decode "$WORK/cell.spm" -o "$WORK/cell.obj" --bytes 3000
expect "an at-place prefix has the cell prefix's positions" \
  cmp -s <(awk '$1 == "v" {print $2, $3, $4}' "$WORK/at_place.obj") <(awk '$1 == "v" {print $2, $3, $4}' "$WORK/cell.obj")
expect "an at-place prefix has other colours" \
  test "$(awk '$1 == "v" {print $5, $6, $7}' "$WORK/at_place.obj" | md5sum)" != "$(awk '$1 == "v" {print $5, $6, $7}' "$WORK/cell.obj" | md5sum)"
run bad_drawn encode "$WORK/painted.ply" -o "$WORK/out/bad_drawn.spm" --drawn-means nearest
expect "--drawn-means nearest is an invalid argument, exit 2 (got $rc)" test "$rc" -eq 2
expect "--drawn-means nearest: no output file" out_is_empty

# ---- convert --drop-unreferenced: only the vertices no face uses go
printf 'OFF\n5 1 0\n0 0 0\n1 0 0\n9 9 9\n0 1 0\n8 8 8\n3 0 1 3\n' >"$WORK/loose.off"
run convert_keep convert "$WORK/loose.off" -o "$WORK/loose_kept.ply"
expect "convert keeps unreferenced vertices by default ($(ply_vertices "$WORK/loose_kept.ply"))" \
  test "$(ply_vertices "$WORK/loose_kept.ply")" = 5
run convert_drop convert "$WORK/loose.off" -o "$WORK/loose_dropped.ply" --drop-unreferenced
expect "convert --drop-unreferenced exits 0 (got $rc)" test "$rc" -eq 0
expect "convert --drop-unreferenced keeps 3 of 5 vertices ($(ply_vertices "$WORK/loose_dropped.ply"))" \
  test "$(ply_vertices "$WORK/loose_dropped.ply")" = 3
expect "convert --drop-unreferenced says what it dropped" grep -q '2 unreferenced vertices dropped' "$WORK/convert_drop.err"
run convert_drop_roundtrip encode "$WORK/loose_dropped.ply" -o "$WORK/loose.spm" --qp 8
expect "the dropped mesh encodes (got $rc)" test "$rc" -eq 0
printf 'COFF\n5 1 0\n0 0 0 9 9 9\n1 0 0 9 9 9\n9 9 9 255 0 0\n0 1 0 9 9 9\n8 8 8 255 0 0\n3 0 1 3\n' >"$WORK/loose.coff"
run encode_loose encode "$WORK/loose.coff" -o "$WORK/loose_colours.spm" --qp 8
expect "encode of a coloured mesh with unused vertices exits 0 (got $rc)" test "$rc" -eq 0
expect "encode says 2 of its 5 vertices go to a tree of their own" \
  grep -q '2 of 5 vertices are used by no face: coded after the surface' "$WORK/encode_loose.err"
run info_loose info --json "$WORK/loose_colours.spm"
expect "info gives the stream's isolated_count, 2" grep -q '"isolated_count": *2' "$WORK/info_loose.out"
run decode_loose decode "$WORK/loose_colours.spm" -o "$WORK/loose_full.ply"
expect "the whole stream gives all 5 vertices back" test "$(ply_vertices "$WORK/loose_full.ply")" = 5
run encode_loose_q encode "$WORK/loose.coff" -o "$WORK/loose_colours_q.spm" --qp 8 -q
expect "encode -q says nothing of them" test ! -s "$WORK/encode_loose_q.err"
expect "without them no such note" test "$(grep -c 'used by no face' "$WORK/convert_drop_roundtrip.err")" -eq 0

# ---- rd: argument errors leave no folder; a small sweep writes its table and pictures
run rd_bad_rate rd "$WORK/painted.ply" -o "$WORK/out/rd" --rates 1,x --no-draco
expect "rd --rates 1,x is a usage error, exit 1 (got $rc)" test "$rc" -eq 1
expect "rd --rates 1,x: one line on stderr" test "$(lines "$WORK/rd_bad_rate.err")" -eq 1
expect "rd --rates 1,x: no output folder" out_is_empty
run rd_zero_rate rd "$WORK/painted.ply" -o "$WORK/out/rd" --rates 0,2 --no-draco
expect "rd --rates 0,2 exits non-zero (got $rc)" test "$rc" -ne 0
expect "rd --rates 0,2: no output folder" out_is_empty
run rd_bad_split rd "$WORK/painted.ply" -o "$WORK/out/rd" --split middle,no_such_mode --no-draco
expect "rd with an unknown split mode is an invalid argument, exit 2 (got $rc)" test "$rc" -eq 2
expect "rd with an unknown split mode: one line on stderr" test "$(lines "$WORK/rd_bad_split.err")" -eq 1
expect "rd with an unknown split mode: no output folder" out_is_empty
run rd_small rd "$WORK/painted.ply" -o "$WORK/rd" --rates 1,4 --samples 2000 --no-draco --quiet
expect "rd on the painted sample exits 0 (got $rc)" test "$rc" -eq 0
expect "rd --quiet prints nothing" test ! -s "$WORK/rd_small.out" -a ! -s "$WORK/rd_small.err"
expect "rd.csv has a header, rows 1, 4, full and the references at 1, 4" \
  test "$(cut -d, -f1,2 "$WORK/rd/rd.csv" 2>/dev/null | tr '\n' ' ')" = \
  "split,rate_bpv middle,1 middle,4 middle,full simplified,1 simplified,4 "
for f in rd.json rd_hausdorff.png rd_color_dE.png rd_ssim.png side_by_side_1.png side_by_side_4.png \
  side_by_side_full.png; do
  expect "rd wrote $f" test -s "$WORK/rd/$f"
done
run rd_no_reference rd "$WORK/painted.ply" -o "$WORK/rd_noref" --rates 2 --samples 2000 --no-draco --no-reference --quiet
expect "rd --no-reference: no simplified rows" test "$(cut -d, -f1 "$WORK/rd_noref/rd.csv" 2>/dev/null | tr '\n' ' ')" = \
  "split middle middle "
run rd_skip rd "$WORK/painted.ply" -o "$WORK/rd_skip" --rates 2 --samples 2000 --no-draco --no-reference --quiet \
  --skip COLOR
expect "rd --skip COLOR exits 0 (got $rc)" test "$rc" -eq 0
expect "rd --skip COLOR: no colour error measured (rd.csv's color_dE is empty)" \
  test "$(cut -d, -f8 "$WORK/rd_skip/rd.csv" 2>/dev/null | tr '\n' ' ')" = "color_dE   "
expect "rd --skip COLOR: more vertices at 2 bpv than with the colours" \
  test "$(sed -n 2p "$WORK/rd_skip/rd.csv" | cut -d, -f4)" -gt "$(sed -n 2p "$WORK/rd_noref/rd.csv" | cut -d, -f4)"
run rd_keep_none rd "$WORK/painted.ply" -o "$WORK/out/rd" --rates 2 --no-draco --keep no_such_attribute
expect "rd --keep of an attribute the input lacks is an invalid argument, exit 2 (got $rc)" test "$rc" -eq 2
expect "rd --keep of an attribute the input lacks: no output folder" out_is_empty

echo "$((checks - failures)) of $checks checks passed"
if [ "$failures" -ne 0 ]; then
  for f in "$WORK"/*.err; do
    [ -s "$f" ] && { echo "--- $(basename "$f")"; head -n 5 "$f"; }
  done
  exit 1
fi
exit 0
