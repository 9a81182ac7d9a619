// Scores the pipelines on the real data sets (examples/eval/real_data_eval.hpp, docs/pipelines/real-data.md) and
// prints the tables: MSL ball recall and precision by leave-one-image-out, and which SUN RGB-D
// furniture boxes the obstacle detector finds.
//
//   parvis_real_data_eval --data DIR [--backend cpu|opencl|auto] [--sweep]
//
// DIR holds msl/ and sunrgbd_kv2/. --sweep also prints the overall ball scores over a grid of LUT
// settings (bits, min_samples, purity), the search behind the defaults.
#include <cstdio>
#include <exception>
#include <string>

#include "cli/command_line.hpp"
#include "eval/real_data_eval.hpp"

namespace {

void print_balls(const parvis_examples::BallEvaluation& e, bool details) {
  std::printf("%-36s %5s %4s %4s %4s %7s %9s %9s\n", "held-out image", "balls", "TP", "FP", "FN", "recall", "precision",
              "LUT cells");
  for (const auto& r : e.images) {
    const double recall = r.balls ? static_cast<double>(r.true_positives) / r.balls : 0.0;
    const int detected = r.true_positives + r.false_positives;
    const double precision = detected ? static_cast<double>(r.true_positives) / detected : 0.0;
    std::printf("%-36s %5d %4d %4d %4d %7.2f %9.2f %9lld\n", r.name.c_str(), r.balls, r.true_positives,
                r.false_positives, r.false_negatives, recall, precision, static_cast<long long>(r.lut_cells));
  }
  std::printf("%-36s %5d %4d %4d %4d %7.2f %9.2f\n", "overall", e.balls, e.true_positives, e.false_positives,
              e.false_negatives, e.recall(), e.precision());
  if (!details) return;
  std::printf("\nregions of >= 10 pixels after morphology (centroid, bbox, pixels, expected width, verdict, match):\n");
  for (const auto& r : e.images) {
    std::printf("  %s\n", r.name.c_str());
    std::size_t d = 0;
    for (std::size_t i = 0; i < r.regions.size(); ++i) {
      const parvis::Region& g = r.regions[i];
      const bool is_detection = r.verdicts[i] == parvis_examples::BallVerdict::ball;
      const int box = is_detection ? r.matched_box[d++] : -1;
      if (g.count < 10) continue;
      std::printf("    (%6.1f, %6.1f) %3dx%-3d %6lld  expected %5.1f  %-10s %s\n", g.centroid_x, g.centroid_y,
                  g.max_x - g.min_x + 1, g.max_y - g.min_y + 1, static_cast<long long>(g.count),
                  r.size_model.width_at(g.max_y + 1), to_string(r.verdicts[i]),
                  !is_detection ? ""
                  : box >= 0    ? ("ball box " + std::to_string(box)).c_str()
                                : "FALSE POSITIVE");
    }
  }
}

void sweep(const parvis::Executor& ex, const std::vector<parvis_examples::MslImage>& images) {
  std::printf("\nLUT settings sweep (overall, leave-one-image-out)\n%-8s %11s %6s %4s %4s %4s %7s %9s\n", "bits",
              "min_samples", "purity", "TP", "FP", "FN", "recall", "precision");
  for (int bits : {5, 6, 7})
    for (int min_samples : {1, 2, 4, 8})
      for (double purity : {0.3, 0.5, 0.7, 0.9}) {
        parvis_examples::BallEvalOptions o;
        o.bits = {bits, bits, bits};
        o.samples = {min_samples, purity};
        const auto e = parvis_examples::evaluate_msl_balls(ex, images, o);
        std::printf("%d/%d/%d    %11d %6.1f %4d %4d %4d %7.2f %9.2f\n", bits, bits, bits, min_samples, purity,
                    e.true_positives, e.false_positives, e.false_negatives, e.recall(), e.precision());
      }
}

void print_obstacles(const parvis_examples::SunFrameResult& r) {
  std::printf(
      "\nSUN RGB-D frame %s (camera %.0f mm above the floor): %d of %zu boxes found, %zu detections, %d on no box\n",
      r.id.c_str(), r.camera_height_mm, r.found(), r.boxes.size(), r.detections.size(), r.unmatched());
  std::printf("  %-16s %-8s %10s %22s %18s\n", "label", "result", "detections", "footprint cells covered",
              "centre (x, y) m");
  for (const auto& b : r.boxes)
    std::printf("  %-16s %-8s %10d %13lld of %-6lld  (%5.2f, %5.2f)\n", b.box.name.c_str(),
                b.found() ? "found" : "MISSED", b.detections_inside, static_cast<long long>(b.obstacle_cells),
                static_cast<long long>(b.cells), b.box.centre.x(), b.box.centre.y());
  std::printf("  detections (label frame: x right, y forward, m):\n");
  for (const auto& d : r.detections) {
    std::string boxes;
    for (int b : d.boxes) boxes += (boxes.empty() ? "" : ", ") + r.boxes[static_cast<std::size_t>(b)].box.name;
    std::printf("    (%5.2f, %5.2f) %-13s %4lld cells %5.2f x %4.2f m  %s\n", d.upright.x(), d.upright.y(),
                to_string(d.obstacle.kind), static_cast<long long>(d.obstacle.cells), d.obstacle.extent.y() / 1000.0f,
                d.obstacle.extent.x() / 1000.0f, boxes.empty() ? "MATCHES NO BOX" : boxes.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string data, backend = "auto";
  bool do_sweep = false, details = false;
  parvis_cli::CommandLine cli("parvis_real_data_eval", "--data DIR [options]",
                              "The RGB-D pipelines on the real frames in the shared data: MSL balls (leave one image\n"
                              "out) and SUN RGB-D Kinect v2 obstacles against their 3-D boxes.");
  cli.value("--data", "DIR", data, "the folder holding msl/ and sunrgbd_kv2/");
  cli.value("--backend", "SPEC", backend, "cpu | cpu:N | opencl | auto (default auto)");
  cli.flag("--regions", details, "print every ball region");
  cli.flag("--sweep", do_sweep, "sweep the LUT options");
  if (const auto code = cli.parse(argc, argv)) return *code;
  if (data.empty()) {
    std::fprintf(stderr, "parvis_real_data_eval: --data DIR is required (the folder holding msl/ and sunrgbd_kv2/)\n");
    return 2;
  }
  try {
    const parvis::Executor ex(backend);
    const parvis_examples::BallEvalOptions o;
    std::printf(
        "backend: %s\n\nMSL balls, leave-one-image-out (LUT BGR %d/%d/%d from the other images, min_samples %d, "
        "purity %.2f, colour growth %d, background veto %.2f)\n",
        ex.description().c_str(), o.bits.c0, o.bits.c1, o.bits.c2, o.samples.min_samples, o.samples.purity,
        o.colour_growth, o.background_veto);
    const auto images = parvis_examples::load_msl_images(data + "/msl");
    print_balls(parvis_examples::evaluate_msl_balls(ex, images), details);
    if (do_sweep) sweep(ex, images);
    for (const char* id : {"000001", "000002"})
      print_obstacles(parvis_examples::evaluate_sun_frame(ex, data + "/sunrgbd_kv2", id));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parvis_real_data_eval: %s\n", e.what());
    return 1;
  }
  return 0;
}
