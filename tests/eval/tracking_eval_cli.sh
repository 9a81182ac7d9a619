#!/usr/bin/env bash
# parvis_tracking_eval end to end on one built-in sequence and on a sequence file: it prints its
# row and writes tracking.json with the keys the docs name; --help exits 0 on stdout; an unknown
# option, an unknown sequence and an unreadable file are errors. Usage: tracking_eval_cli.sh <parvis_tracking_eval>
set -u
tool="$1"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$tool" --help > "$out/help" 2> "$out/help.err" || fail "--help exited $?"
grep -q "usage: parvis_tracking_eval" "$out/help" || fail "--help printed no usage on stdout"

"$tool" --sequence lob --out "$out/tracking.json" > "$out/run.log" 2>&1 || fail "lob: $(tail -3 "$out/run.log")"
grep -q "^lob " "$out/run.log" || fail "no row for lob in $(cat "$out/run.log")"
for key in '"name": "lob"' raw_position_rmse_m reference_position_rmse_m tracker_position_rmse_m \
  tracker_velocity_rmse_mps landing_error_m false_confirmed_tracks; do
  grep -q "$key" "$out/tracking.json" || fail "tracking.json lacks $key: $(head -c 400 "$out/tracking.json")"
done

# A sequence file in the YAML form of docs/sim/sequences.md: a ball rolling straight ahead.
cat > "$out/roll.yml" <<'YAML'
%YAML:1.0
---
format: parvis-sim-sequence
version: 1
name: straight_roll
rate_hz: 30
duration_s: 1
scene:
  format: parvis-sim-scene
  version: 1
  observer: { x: 0, y: 0, heading: 0 }
  camera_mount: { x: 0, y: 0, height: 700, yaw: 0, pitch: 0.26, roll: 0 }
  objects:
    - { type: ball, name: ball, centre: [2500, 600, 110], colour: [255, 110, 0] }
motions:
  - { object: ball, kind: rolling, velocity: [0, -600, 0], deceleration: 300 }
YAML
"$tool" --sequence-file "$out/roll.yml" --out "$out/file.json" > "$out/file.log" 2>&1 ||
  fail "sequence file: $(tail -3 "$out/file.log")"
grep -q '"name": "straight_roll"' "$out/file.json" || fail "file.json lacks the sequence: $(head -c 300 "$out/file.json")"

expect_error() {  # code, description, then the command line
  local code="$1" what="$2"
  shift 2
  "$@" > "$out/stdout" 2> "$out/stderr"
  local rc=$?
  [ "$rc" -eq "$code" ] && grep -q "^error: " "$out/stderr" || fail "$what: exit code $rc, stderr: $(tail -2 "$out/stderr")"
}
expect_error 2 "an unknown option" "$tool" --frobnicate 3
expect_error 1 "an unknown sequence" "$tool" --sequence no_such_sequence --out "$out/x.json"
expect_error 1 "a missing sequence file" "$tool" --sequence-file "$out/missing.yml" --out "$out/x.json"
echo "tracking_eval_cli: ok"
