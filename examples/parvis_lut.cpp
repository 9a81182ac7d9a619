// parvis_lut: colour look-up tables without writing C++ (docs/tools/parvis_lut.md).
//
//   parvis_lut build --out table.lut [--order bgr|rgb] [--bits 6,6,6] SOURCES...
//   parvis_lut info table.lut
//   parvis_lut render table.lut --image frame.jpg --out picture.png [--class NAME]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cli/command_line.hpp"
#include "lut_tool/build.hpp"
#include "lut_tool/render.hpp"
#include "parvis/error.hpp"
#include "parvis/lut.hpp"

namespace {

using parvis_cli::CommandLine;

const char* const overview =
    "usage: parvis_lut <subcommand> [options]   (parvis_lut <subcommand> --help for its options)\n\n"
    "Makes, inspects and tries out parvis colour look-up tables (.lut files).\n\n"
    "subcommands:\n"
    "  build    make a table from HSV/YUV boxes, YOLO-labelled images, image+mask pairs and Bit-Bots tables\n"
    "  info     print a table's channel order, bits, classes and the cells classes share\n"
    "  render   segment an image with a table: the image beside a false-colour picture, pixel shares printed\n";

std::string percent(double part, double whole) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f%%", whole > 0 ? 100.0 * part / whole : 0.0);
  return text;
}

std::string order_name(parvis::ChannelOrder o) { return o == parvis::ChannelOrder::rgb ? "rgb" : "bgr"; }

std::string bits_text(const parvis::LutBits& b) {
  return std::to_string(b.c0) + "," + std::to_string(b.c1) + "," + std::to_string(b.c2);
}

[[noreturn]] void fail(const std::string& message) { parvis::detail::throw_error(message); }

parvis::LutBits parse_bits(const std::string& text) {
  int v[3] = {0, 0, 0};
  std::size_t n = 0, start = 0;
  bool ok = true;
  while (ok && start <= text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    int b = 0;
    ok = n < 3 && parvis_lut::parse_int(text.substr(start, comma - start), b) && b >= 1 && b <= 8;
    if (ok) v[n++] = b;
    start = comma + 1;
  }
  if (!ok || n != 3) fail("--bits: expected three bit counts 1..8 like 6,6,6, got '" + text + "'");
  return {v[0], v[1], v[2]};
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    const std::string item = parvis_lut::trim(text.substr(start, comma - start));
    if (item.empty()) fail("--classes: an empty class name in '" + text + "'");
    out.push_back(item);
    start = comma + 1;
  }
  return out;
}

// A usage mistake the parser cannot see (a missing required option): said like its own, exit 2.
int mistake(const CommandLine& cli, const std::string& problem) {
  std::fprintf(stderr, "%s: %s; see %s --help\n", cli.program().c_str(), problem.c_str(), cli.program().c_str());
  return 2;
}

int build(int argc, char** argv) {
  std::string out, order = "bgr", bits = "6,6,6", classes, names, background = "outside", min_samples = "1",
                   purity = "0.5";
  std::vector<std::string> hsv, yuv, yolo, masks, bitbots, bitbots_yaml;
  CommandLine cli("parvis_lut build", "--out table.lut [--order bgr|rgb] [--bits 6,6,6] SOURCES...",
                  "Builds one table from any mix of sources; a class named by several of them gets the union\n"
                  "of their cells. At most 8 classes. A YOLO box is a rectangle: a ball's box holds carpet in\n"
                  "its corners too (as in the MSL images), and --purity is what keeps those colours out.");
  cli.value("--out", "FILE", out, "the table to write");
  cli.value("--order", "bgr|rgb", order, "the channel order the robot's images have (default bgr, OpenCV's)");
  cli.value("--bits", "B0,B1,B2", bits, "bits kept per channel, 1..8 each (default 6,6,6: a 256 KiB table)");
  cli.values("--hsv", "FILE", hsv,
             "YAML of classes, each a list of OpenCV 8-bit HSV boxes\n"
             "- [h_lo, h_hi, s_lo, s_hi, v_lo, v_hi] (H 0..179, wraps when h_lo > h_hi)");
  cli.values("--yuv", "FILE", yuv, "the same with [y_lo, y_hi, u_lo, u_hi, v_lo, v_hi] (OpenCV's BGR2YUV)");
  cli.values("--yolo", "LIST", yolo,
             "a file of image paths (relative to its folder), each with a Darknet\n"
             "label <name>.txt beside it: pixels inside a class's boxes are its samples");
  cli.value("--classes", "A,B,...", classes, "the label classes to learn (without --names: id k is the k-th)");
  cli.value("--names", "obj.names", names, "the label class names, one a line (line k names id k)");
  cli.value("--background", "outside|none", background,
            "outside: pixels outside every box count against purity (default)");
  cli.value("--min-samples", "N", min_samples, "labelled pixels a cell needs for a class (default 1)");
  cli.value("--purity", "P", purity, "share of a cell's labelled pixels that must be the class (default 0.5)");
  cli.values("--mask", "CLASS=IMG:MASK", masks, "an image and a u8 mask of it (non-zero = CLASS)");
  cli.values("--bitbots", "CLASS=PNG", bitbots, "a Bit-Bots vision-color-config table (768x256 planes)");
  cli.values("--bitbots-yaml", "CLASS=YAML", bitbots_yaml, "a Bit-Bots colour space: red/green/blue lists of colours");
  if (const auto code = cli.parse(argc, argv)) return *code;
  if (out.empty()) return mistake(cli, "--out is required");

  parvis_lut::BuildRequest r;
  if (order != "bgr" && order != "rgb") fail("--order: expected bgr or rgb, got '" + order + "'");
  r.order = order == "rgb" ? parvis::ChannelOrder::rgb : parvis::ChannelOrder::bgr;
  r.bits = parse_bits(bits);
  if (!cli.given("--order")) cli.note_default("--order bgr (OpenCV's channel order)");
  if (!cli.given("--bits")) cli.note_default("--bits 6,6,6");
  r.hsv = hsv;
  r.yuv = yuv;
  r.yolo = yolo;
  for (const auto& s : bitbots) r.bitbots.push_back(parvis_lut::parse_class_source("--bitbots", s, false));
  for (const auto& s : bitbots_yaml)
    r.bitbots_yaml.push_back(parvis_lut::parse_class_source("--bitbots-yaml", s, false));
  for (const auto& s : masks) r.masks.push_back(parvis_lut::parse_class_source("--mask", s, true));
  if (!yolo.empty()) {
    if (!names.empty()) r.names = parvis_lut::read_names(names);
    if (!classes.empty()) {
      r.yolo_classes = split_commas(classes);
    } else if (!r.names.empty()) {
      r.yolo_classes = r.names;
      std::string all;
      for (const auto& n : r.names) all += (all.empty() ? "" : ",") + n;
      cli.note_default("--classes " + all + " (every class of --names)");
    }
    if (names.empty() && !classes.empty()) cli.note_default("label class id k is the k-th name of --classes");
    if (background != "outside" && background != "none")
      fail("--background: expected outside or none, got '" + background + "'");
    r.background_outside = background == "outside";
    if (!cli.given("--background")) cli.note_default("--background outside");
  } else if (!classes.empty() || !names.empty() || cli.given("--background")) {
    fail("--classes, --names and --background belong to --yolo, which is not given");
  }
  if (!yolo.empty() || !masks.empty()) {
    int n = 0;
    if (!parvis_lut::parse_int(min_samples, n) || n < 1)
      fail("--min-samples: expected an integer >= 1, got '" + min_samples + "'");
    double p = 0;
    if (!parvis_lut::parse_double(purity, p) || p < 0 || p > 1)
      fail("--purity: expected a number in [0, 1], got '" + purity + "'");
    r.samples = {n, p};
    if (!cli.given("--min-samples")) cli.note_default("--min-samples 1");
    if (!cli.given("--purity")) cli.note_default("--purity 0.5");
  } else if (cli.given("--min-samples") || cli.given("--purity")) {
    fail("--min-samples and --purity belong to the sample sources (--yolo, --mask), and none is given");
  }

  const parvis_lut::BuildResult result = parvis_lut::build_table(r);
  const parvis::Lut& lut = result.lut;
  for (const auto& note : result.notes) std::printf("%s\n", note.c_str());
  std::printf("table: %s, bits %s, %zu cells\n", order_name(lut.order()).c_str(), bits_text(lut.bits()).c_str(),
              lut.cells());
  const std::vector<std::int64_t> cells = parvis_lut::class_cells(lut);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    std::string line = "  class " + std::to_string(k) + " " + lut.class_names()[k] + ": " + std::to_string(cells[k]) +
                       " cells (" + percent(static_cast<double>(cells[k]), static_cast<double>(lut.cells())) +
                       " of the table)";
    if (result.pixels[k] >= 0)
      line += ", from " + std::to_string(static_cast<long long>(result.pixels[k])) + " labelled px";
    std::printf("%s\n", line.c_str());
  }
  lut.save(out);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

// info and render take the table as their first word; the rest goes to the parser.
std::vector<char*> without_table(int argc, char** argv, std::string& table) {
  std::vector<char*> rest{argv[0]};
  int first = 1;
  if (argc > 1 && argv[1][0] != '-') {
    table = argv[1];
    first = 2;
  }
  for (int i = first; i < argc; ++i) rest.push_back(argv[i]);
  return rest;
}

int info(int argc, char** argv) {
  std::string table;
  std::vector<char*> args = without_table(argc, argv, table);
  CommandLine cli("parvis_lut info", "table.lut",
                  "Prints a table's channel order, bits, size, the cells of each class\n"
                  "and, for each pair of classes that share cells, how many.");
  if (const auto code = cli.parse(static_cast<int>(args.size()), args.data())) return *code;
  if (table.empty()) return mistake(cli, "the table file is required");
  const parvis::Lut lut = parvis::Lut::load(table);
  std::printf("table: %s\norder: %s\nbits: %s\nsize: %zu cells (%zu bytes)\nclasses: %zu\n", table.c_str(),
              order_name(lut.order()).c_str(), bits_text(lut.bits()).c_str(), lut.cells(), lut.cells(),
              lut.class_names().size());
  const std::vector<std::int64_t> cells = parvis_lut::class_cells(lut);
  for (std::size_t k = 0; k < cells.size(); ++k)
    std::printf("  %zu %s: %lld cells (%s)\n", k, lut.class_names()[k].c_str(), static_cast<long long>(cells[k]),
                percent(static_cast<double>(cells[k]), static_cast<double>(lut.cells())).c_str());
  const auto shared = parvis_lut::overlaps(lut);
  if (shared.empty()) std::printf("overlap: none\n");
  for (const auto& o : shared)
    std::printf("overlap: %s & %s: %lld cells\n", lut.class_names()[static_cast<std::size_t>(o.a)].c_str(),
                lut.class_names()[static_cast<std::size_t>(o.b)].c_str(), static_cast<long long>(o.cells));
  return 0;
}

int render(int argc, char** argv) {
  std::string table, image_path, out, only;
  std::vector<char*> args = without_table(argc, argv, table);
  CommandLine cli("parvis_lut render", "table.lut --image frame.jpg --out picture.png [--class NAME]",
                  "Segments an image with a table: writes the image beside a false-colour picture of each\n"
                  "pixel's class (its lowest class where several match, black for none) with a legend, and\n"
                  "prints the pixels of each class.");
  cli.value("--image", "FILE", image_path,
            "the image to segment (read as OpenCV reads it, then put in the table's order)");
  cli.value("--out", "FILE", out, "the picture to write (.png)");
  cli.value("--class", "NAME", only, "show only this class");
  if (const auto code = cli.parse(static_cast<int>(args.size()), args.data())) return *code;
  if (table.empty()) return mistake(cli, "the table file is required");
  if (image_path.empty() || out.empty()) return mistake(cli, "--image and --out are required");
  const parvis::Lut lut = parvis::Lut::load(table);
  const auto& names = lut.class_names();
  if (!only.empty() && std::find(names.begin(), names.end(), only) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    fail("--class: the table has no class '" + only + "' (it has: " + (list.empty() ? "none" : list) + ")");
  }
  const int chosen = only.empty() ? -1 : lut.class_index(only);
  const cv::Mat bgr = parvis_lut::read_colour(image_path, parvis::ChannelOrder::bgr, "--image");
  cv::Mat indexed = bgr;
  if (lut.order() == parvis::ChannelOrder::rgb) cv::cvtColor(bgr, indexed, cv::COLOR_BGR2RGB);
  const parvis_lut::Segmentation s = parvis_lut::segment(lut, indexed, chosen);
  const double total = static_cast<double>(bgr.total());
  std::printf("image: %s, %dx%d, table order %s\n", image_path.c_str(), bgr.cols, bgr.rows,
              order_name(lut.order()).c_str());
  for (std::size_t k = 0; k < s.count.size(); ++k)
    if (chosen < 0 || static_cast<std::size_t>(chosen) == k)
      std::printf("  %s: %lld px (%s)\n", lut.class_names()[k].c_str(), static_cast<long long>(s.count[k]),
                  percent(static_cast<double>(s.count[k]), total).c_str());
  std::printf("  no class: %lld px (%s)\n", static_cast<long long>(s.none),
              percent(static_cast<double>(s.none), total).c_str());
  if (s.several) std::printf("  in several classes: %lld px\n", static_cast<long long>(s.several));
  if (!cv::imwrite(out, parvis_lut::render_picture(lut, bgr, s, chosen))) fail("--out: cannot write '" + out + "'");
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "%s", overview);
    return 2;
  }
  const std::string command = argv[1];
  if (command == "--help" || command == "-h") {
    std::printf("%s", overview);
    return 0;
  }
  return parvis_cli::exit_code_of([&] {
    if (command == "build") return build(argc - 1, argv + 1);
    if (command == "info") return info(argc - 1, argv + 1);
    if (command == "render") return render(argc - 1, argv + 1);
    std::fprintf(stderr, "parvis_lut: unknown subcommand '%s' (build, info or render); see parvis_lut --help\n",
                 command.c_str());
    return 2;
  });
}
