#!/usr/bin/env bash
# parvis_lut end to end: the command-line conventions, each source kind on the fixtures of
# tests/data/lut_tool, info and render; with the shared data, a Bit-Bots table against the pixel count
# its README gives, and a table learned from three YOLO-labelled MSL images.
# Usage: test_parvis_lut.sh <parvis_lut> <fixture dir> [<data dir>]
set -u
tool="$1"
fixtures="$2"
data="${3:-}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# expect <code> <name> <command...>: runs it, output in $out/<name>.out and .err, checks the exit code.
expect() {
  local code="$1" name="$2"
  shift 2
  "$@" > "$out/$name.out" 2> "$out/$name.err"
  local got=$?
  [ "$got" -eq "$code" ] || fail "$name: exit $got, expected $code; stdout: $(tail -3 "$out/$name.out"); stderr: $(cat "$out/$name.err")"
}
has() {  # file, extended regex, what
  grep -Eq -e "$2" "$1" || fail "$3: no match for '$2' in $1: $(head -c 600 "$1")"
}

# The conventions of examples/cli/command_line.hpp.
expect 0 help "$tool" --help
has "$out/help.out" "subcommands" "--help"
has "$out/help.out" "render" "--help"
expect 0 build_help "$tool" build --help
has "$out/build_help.out" "--bitbots-yaml" "build --help"
has "$out/build_help.out" "carpet" "build --help"
expect 2 bad_option "$tool" build --out "$out/x.lut" --frobnicate 3
has "$out/bad_option.err" "'--frobnicate'" "an unknown option"
expect 2 bad_command "$tool" frobnicate
has "$out/bad_command.err" "'frobnicate'" "an unknown subcommand"
expect 2 no_out "$tool" build --hsv "$fixtures/boxes.yaml"
has "$out/no_out.err" "--out" "a missing --out"

# HSV boxes with comments; defaults printed; info reads the classes back.
expect 0 hsv "$tool" build --hsv "$fixtures/boxes.yaml" --out "$out/hsv.lut"
has "$out/hsv.out" "assuming --order bgr" "the default order"
has "$out/hsv.out" "assuming --bits 6,6,6" "the default bits"
has "$out/hsv.out" "class 0 ball: [1-9][0-9]* cells" "the ball class"
expect 0 info "$tool" info "$out/hsv.lut"
has "$out/info.out" "^order: bgr" "info order"
has "$out/info.out" "^bits: 6,6,6" "info bits"
has "$out/info.out" "^classes: 3" "info classes"
has "$out/info.out" "0 ball: [1-9][0-9]* cells" "info ball"
has "$out/info.out" "2 red: [1-9][0-9]* cells" "info red"
expect 0 render_hsv "$tool" render "$out/hsv.lut" --image "$fixtures/two_colours.png" --out "$out/hsv.png"
has "$out/render_hsv.out" "ball: 64 px" "the orange half as ball"
has "$out/render_hsv.out" "field: 32 px" "the green quarter as field"
has "$out/render_hsv.out" "no class: 32 px" "the blue quarter as no class"
[ "$(head -c 8 "$out/hsv.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "render wrote no PNG"
expect 0 render_one "$tool" render "$out/hsv.lut" --image "$fixtures/two_colours.png" --out "$out/one.png" --class field
has "$out/render_one.out" "field: 32 px" "render --class"
grep -q "ball:" "$out/render_one.out" && fail "render --class field still counts ball"
expect 1 render_bad_class "$tool" render "$out/hsv.lut" --image "$fixtures/two_colours.png" --out "$out/x.png" --class goal
has "$out/render_bad_class.err" "--class: the table has no class .goal. \(it has: ball, field, red\)" "render --class of no class"

# Errors: file and line of a malformed box, a 9th class, a missing file; exit 1, "error: " first.
expect 1 bad_yaml "$tool" build --hsv "$fixtures/bad_box.yaml" --out "$out/bad.lut"
has "$out/bad_yaml.err" "^error: .*bad_box.yaml:4: " "a malformed box"
[ -e "$out/bad.lut" ] && fail "a failed build wrote a table"
expect 1 nine "$tool" build --hsv "$fixtures/nine_classes.yaml" --out "$out/nine.lut"
has "$out/nine.err" "^error: .*class 'c9' .*9th class" "a 9th class"
expect 1 missing "$tool" info "$out/missing.lut"
has "$out/missing.err" "^error: " "a missing table"

# A mask source: the orange half marked ball, from 64 labelled pixels; render finds those 64.
expect 0 mask "$tool" build --mask "ball=$fixtures/two_colours.png:$fixtures/two_colours_ball_mask.png" \
  --out "$out/mask.lut"
has "$out/mask.out" "assuming --purity 0.5" "the default purity"
has "$out/mask.out" "class 0 ball: 1 cells .*from 64 labelled px" "the mask's samples"
expect 0 render_mask "$tool" render "$out/mask.lut" --image "$fixtures/two_colours.png" --out "$out/mask.png"
has "$out/render_mask.out" "ball: 64 px" "the mask-trained ball"

# The Bit-Bots colour-space YAML: three colours, two of them in one 6-bit cell.
expect 0 space6 "$tool" build --bitbots-yaml "field=$fixtures/colour_space.yaml" --out "$out/space6.lut"
has "$out/space6.out" "class 0 field: 2 cells" "a colour space at 6,6,6"
expect 0 space8 "$tool" build --bitbots-yaml "field=$fixtures/colour_space.yaml" --bits 8,8,8 --order rgb \
  --out "$out/space8.lut"
has "$out/space8.out" "class 0 field: 3 cells" "a colour space at 8,8,8"
# Sources add to one table.
expect 0 mixed "$tool" build --hsv "$fixtures/boxes.yaml" --bitbots-yaml "field=$fixtures/colour_space.yaml" \
  --mask "ball=$fixtures/two_colours.png:$fixtures/two_colours_ball_mask.png" --out "$out/mixed.lut"
has "$out/mixed.out" "class 1 field: " "field from two sources"

if [ -n "$data" ]; then
  bb="$data/bitbots_lut"
  # Their README: the Teheran2014 yellow table on TorBallTestBild gives 912 pixels (the goal), in
  # either channel order as long as the table's order is the image's as read.
  for order in bgr rgb; do
    expect 0 "bb_$order" "$tool" build --bitbots "yellow=$bb/vision-color-config/Teheran2014/yellow.png" \
      --bits 8,8,8 --order "$order" --out "$out/bb_$order.lut"
    expect 0 "bb_render_$order" "$tool" render "$out/bb_$order.lut" --image "$bb/TorBallTestBild.png" \
      --out "$out/bb_$order.png"
    has "$out/bb_render_$order.out" "yellow: 912 px" "the Bit-Bots goal pixels, order $order"
  done
  expect 1 bb_size "$tool" build --bitbots "yellow=$bb/TorBallTestBild.png" --out "$out/x.lut"
  has "$out/bb_size.err" "1280x720" "a picture given as a Bit-Bots table"

  # Three MSL images through a list of relative paths (the list's folder holds a link to the images).
  msl="$data/msl_train"
  ln -s "$msl/images" "$out/images"
  awk -F, 'NR >= 2 && NR <= 4 {print "images/" $1}' "$msl/index.csv" > "$out/msl.txt"
  expect 0 yolo "$tool" build --yolo "$out/msl.txt" --names "$msl/obj.names" --classes ball --out "$out/msl.lut"
  has "$out/yolo.out" "yolo: 3 images; ball [1-9][0-9]* boxes" "the MSL labels"
  has "$out/yolo.out" "class 0 ball: [1-9][0-9]* cells .*from [1-9][0-9]* labelled px" "a ball class from MSL"
  expect 0 yolo_info "$tool" info "$out/msl.lut"
  has "$out/yolo_info.out" "0 ball: [1-9][0-9]* cells" "info of the MSL table"
fi
echo "test_parvis_lut: passed"
