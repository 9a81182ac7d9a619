#!/usr/bin/env bash
# The demo's command line as a new user meets it: --help, mistakes named before anything runs, every
# assumed default printed, unit and sign mistakes in --pose refused or warned about, and real frames
# of any size through plain intrinsics. Usage: demo_cli.sh <parvis_demo> [<shared data folder>]
set -u
demo="$1"
data="${2:-}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

run() { "$demo" "$@" > "$out/stdout" 2> "$out/stderr"; echo $?; }

# expect <exit code> <text that stderr or stdout must hold> <description> -- args...
expect() {
  local code="$1" text="$2" what="$3"
  shift 4
  local rc
  rc="$(run "$@")"
  [ "$rc" = "$code" ] || fail "$what: exit code $rc, not $code: $(tail -2 "$out/stderr")"
  grep -qF -- "$text" "$out/stdout" "$out/stderr" || fail "$what: no '$text' in: $(cat "$out/stdout" "$out/stderr" | tail -3)"
}

expect 0 "usage: parvis_demo" "--help" -- --help
[ -s "$out/stderr" ] && fail "--help wrote to stderr"
grep -q -- "--intrinsics" "$out/stdout" || fail "--help does not list --intrinsics"
expect 2 "unknown option '--colur'" "a misspelt option" -- --colur x.png
expect 2 "needs a value" "an option without its value" -- --out
expect 2 "given twice" "an option given twice" -- --out . --out .
expect 2 "unexpected argument 'frame.png'" "a stray word" -- frame.png
expect 1 "--out: $out/missing is not an existing folder" "a missing --out folder" -- --out "$out/missing"
expect 1 "give --depth too" "--pose without --depth" -- --out "$out" --pose 1,2,3
expect 1 "--depth needs --colour" "--depth alone" -- --out "$out" --depth d.png

# The built-in scene prints what it assumed.
expect 0 "assuming --backend auto" "the built-in scene" -- --out "$out"
grep -q "assuming the default pipeline configuration" "$out/stdout" || fail "the default config is not printed"
grep -q '"schema_version": 2' "$out/detections.json" || fail "detections.json has no schema_version 2"

if [ -n "$data" ]; then
  sun="$data/sunrgbd_kv2"
  frame=(--depth "$sun/depth_mm_reconstructed/000001.png" --colour "$sun/image/000001.jpg")
  k="$sun/calib/000001.txt"
  expect 1 "--camera: $out/nowhere does not exist" "a missing --camera" -- --out "$out" "${frame[@]}" --camera "$out/nowhere"
  expect 1 "takes 512x424 depth and 1920x1080 colour, got 730x530" "Kinect parameters on a 730x530 frame" -- \
    --out "$out" "${frame[@]}" --camera "$data/kinect2_params/kinect_v2_device_a.txt"
  expect 1 "expected 6 values" "a pose with 7 values" -- --out "$out" "${frame[@]}" --intrinsics "$k" --pose 0,0,700,0,0.26,0,1
  expect 1 "--pose takes millimetres (0.7 m is 700 mm)" "a height in metres" -- \
    --out "$out" "${frame[@]}" --intrinsics "$k" --pose 0,0,0.7,0,0.26,0
  expect 1 "15 degrees is 0.261799 rad" "a pitch in degrees" -- --out "$out" "${frame[@]}" --intrinsics "$k" --pose 0,0,700,0,15,0
  expect 1 "at or under the floor" "a camera under the floor" -- --out "$out" "${frame[@]}" --intrinsics "$k" --pose 0,0,-700,0,0.2,0
  expect 0 "above the horizon, at the sky" "a camera looking at the sky" -- \
    --out "$out" "${frame[@]}" --intrinsics "$k" --pose 0,0,1200,0,-1.2,0
  expect 1 "lies outside the 730x530 image" "intrinsics of another resolution" -- \
    --out "$out" "${frame[@]}" --intrinsics 1060,1060,960,540
  # A real 730x530 SUN RGB-D frame (Kinect v2, registered), K from the calib file and as numbers.
  expect 0 "(K, column-major) for 730x530" "a SUN RGB-D frame with its K file" -- \
    --out "$out" "${frame[@]}" --intrinsics "$k" --pose 0,0,1200,0,0.2,0
  grep -q "assuming the simulator's colour table" "$out/stdout" || fail "the default table is not printed"
  grep -q "^obstacle " "$out/stdout" || fail "no obstacle on the SUN RGB-D frame: $(tail -3 "$out/stdout")"
  grep -q '"mode": "rgbd_frame"' "$out/detections.json" || fail "detections.json does not say rgbd_frame"
  grep -q '"depth": \[' "$out/detections.json" || fail "detections.json lacks the depth size"
  expect 0 "fx 529.5 fy 529.5 cx 365.0 cy 265.0" "a SUN RGB-D frame with fx,fy,cx,cy" -- \
    --out "$out" "${frame[@]}" --intrinsics 529.5,529.5,365,265 --pose 0,0,1200,0,0.2,0
  # The floor seen as an obstacle (a roll of the wrong sign) is said, not only printed as a result;
  # the right roll gives no such warning.
  grep -q "floor is probably seen" "$out/stderr" && fail "a warning of a floor obstacle with a plausible pose"
  expect 0 "the floor is probably seen as an obstacle" "a wrong roll sign" -- \
    --out "$out" "${frame[@]}" --intrinsics "$k" --pose 0,0,1200,0,0.2,0.4
  # Two cameras: colour intrinsics and the extrinsic in mm; a translation in metres is refused.
  expect 0 "--colour-intrinsics: fx,fy,cx,cy for 730x530" "separate colour intrinsics and an extrinsic" -- \
    --out "$out" "${frame[@]}" --intrinsics "$k" --colour-intrinsics 529.5,529.5,365,265 \
    --extrinsic 1,0,0,0,1,0,0,0,1,-52,0,0 --pose 0,0,1200,0,0.2,0
  expect 1 "metres where millimetres are expected" "an extrinsic translation in metres" -- \
    --out "$out" "${frame[@]}" --intrinsics "$k" --colour-intrinsics 529.5,529.5,365,265 \
    --extrinsic 1,0,0,0,1,0,0,0,1,-0.052,0,0 --pose 0,0,1200,0,0.2,0
  expect 1 "go with --intrinsics, not with --camera" "an extrinsic with a camera folder" -- \
    --out "$out" "${frame[@]}" --camera "$data/kinect2_calib/299150235147" --extrinsic 1,0,0,0,1,0,0,0,1,0,0,0
  # iai_kinect2 calibrations carry no size: the images give it.
  expect 0 "at the images' sizes, depth 730x530" "an iai_kinect2 folder" -- \
    --out "$out" "${frame[@]}" --camera "$data/kinect2_calib/299150235147" --pose 0,0,1200,0,0.2,0
fi
[ "$failures" -eq 0 ] && echo "demo_cli: passed"
exit "$failures"
