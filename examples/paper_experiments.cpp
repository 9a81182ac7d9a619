// Re-runs the NuBot paper's accuracy experiments in simulation (examples/eval/paper_experiments.hpp),
// prints tables in the paper's form and writes accuracy.json.
//
//   parvis_paper_experiments [--backend cpu|opencl|auto] [--frames 20] [--out DIR]
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command_line.hpp"
#include "eval/paper_experiments.hpp"
#include "parvis/error.hpp"

int main(int argc, char** argv) {
  std::string backend = "auto", out = ".";
  parvis_examples::ExperimentOptions options;
  std::string frames;
  parvis_cli::CommandLine cli("parvis_paper_experiments", "[options]",
                              "Re-runs the NuBot paper's accuracy experiments in simulation, prints tables in the\n"
                              "paper's form and writes accuracy.json.");
  cli.value("--backend", "SPEC", backend, "cpu | cpu:N | opencl | auto (default auto)");
  cli.value("--out", "DIR", out, "folder for accuracy.json (default .)");
  cli.value("--frames", "N", frames, "noisy frames per position (default 20)");
  if (const auto code = cli.parse(argc, argv)) return *code;
  if (!frames.empty())
    if (const auto code = cli.integer("--frames", frames, 1, 100000, options.frames)) return *code;
  try {
    const parvis::Executor ex(backend);
    std::printf("backend: %s, %d noisy frames per position\n", ex.description().c_str(), options.frames);
    const auto results = parvis_examples::run_paper_experiments(ex, options);

    std::printf("\nBall positions on the ground (cm): mean Euclidean error per position, detected/frames\n");
    std::printf("   X\\Y      -100          0        100\n");
    for (std::size_t i = 0; i < results.ball.size(); i += 3) {
      std::printf("%5.0f", results.ball[i].x_cm);
      for (std::size_t k = i; k < i + 3 && k < results.ball.size(); ++k)
        std::printf("  %5.2f %2d/%-2d", results.ball[k].mean_error_cm, results.ball[k].detected,
                    results.ball[k].frames);
      std::printf("\n");
    }
    std::printf("\nObstacle (52 x 52 cm robot) seen from (-80, 0) cm: mean ground-position error\n");
    for (const auto& r : results.obstacle)
      std::printf("  X %4.0f cm: %5.2f cm (max %5.2f), detected %d/%d\n", r.x_cm, r.mean_error_cm, r.max_error_cm,
                  r.detected, r.frames);

    std::printf("\nTable I: mean height error (cm) and variance (cm^2) per height\n");
    std::printf("MHE(cm) ");
    for (int x = 138; x <= 738; x += 100) std::printf(" (%d,0)", x);
    std::printf("   mean  variance\n");
    std::map<float, std::vector<parvis_examples::PositionResult>> by_height;
    for (const auto& r : results.height) by_height[r.z_cm].push_back(r);
    nlohmann::json height_means = nlohmann::json::array();
    for (const auto& [z, rows] : by_height) {
      std::printf("%6.1f  ", z);
      double sum = 0, var = 0;
      int n = 0;
      for (const auto& r : rows) {
        std::printf(" %7.2f", r.detected ? r.mean_height_error_cm : std::nan(""));
        if (r.detected) {
          sum += r.mean_height_error_cm;
          var += r.height_variance_cm2;
          ++n;
        }
      }
      std::printf("  %5.2f  %6.3f\n", n ? sum / n : std::nan(""), n ? var / n : std::nan(""));
      height_means.push_back(n ? sum / n : -1.0);
    }

    double ball_mean, ball_max, obstacle_mean, obstacle_max;
    int ball_missed, obstacle_missed;
    parvis_examples::summarise(results.ball, ball_mean, ball_max, ball_missed);
    parvis_examples::summarise(results.obstacle, obstacle_mean, obstacle_max, obstacle_missed);
    std::printf("\nball: mean %.3f cm, max %.3f cm, %d frames missed (paper: 4.254 cm)\n", ball_mean, ball_max,
                ball_missed);
    std::printf("obstacle: mean %.3f cm, max %.3f cm, %d frames missed (paper: 9.914 cm)\n", obstacle_mean,
                obstacle_max, obstacle_missed);

    nlohmann::json json;
    json["backend"] = ex.description();
    json["frames_per_position"] = options.frames;
    json["ball_mean_error_cm"] = ball_mean;
    json["ball_max_error_cm"] = ball_max;
    json["ball_frames_missed"] = ball_missed;
    json["obstacle_mean_error_cm"] = obstacle_mean;
    json["obstacle_max_error_cm"] = obstacle_max;
    json["obstacle_frames_missed"] = obstacle_missed;
    json["heights_cm"] = {0.0, 27.5, 45.3, 83.6};
    json["height_mean_error_cm"] = height_means;
    auto rows = [](const std::vector<parvis_examples::PositionResult>& list) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& r : list)
        a.push_back({{"x_cm", r.x_cm},
                     {"y_cm", r.y_cm},
                     {"z_cm", r.z_cm},
                     {"frames", r.frames},
                     {"detected", r.detected},
                     {"mean_error_cm", r.mean_error_cm},
                     {"max_error_cm", r.max_error_cm},
                     {"mean_height_error_cm", r.mean_height_error_cm},
                     {"height_variance_cm2", r.height_variance_cm2}});
      return a;
    };
    json["ball_positions"] = rows(results.ball);
    json["obstacle_positions"] = rows(results.obstacle);
    json["height_positions"] = rows(results.height);
    const std::string path = out + "/accuracy.json";
    std::ofstream(path) << json.dump(2) << "\n";
    std::printf("wrote %s\n", path.c_str());
  } catch (const parvis::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
