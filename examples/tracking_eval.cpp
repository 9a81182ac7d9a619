// Runs Perception and the trackers over the simulator's moving sequences and scores them against
// the truth (examples/eval/tracking_eval.hpp, docs/pipelines/tracking.md):
//
//   parvis_tracking_eval [--out tracking.json] [--backend cpu|opencl|auto] [--threads N]
//                        [--seed N] [--sequence NAME]... [--sequence-file FILE.yml]... [--default-physics]
//
// Without --sequence or --sequence-file it runs every built-in tracking sequence. The ball tracker
// is given each sequence's ball physics (rolling friction, bounce), as a team calibrates them on its
// field; --default-physics leaves BallPhysics' defaults instead, to see what a wrong guess costs. Prints one row per
// sequence and writes tracking.json (per sequence: name, raw_position_rmse_m,
// reference_position_rmse_m, tracker_position_rmse_m, tracker_velocity_rmse_mps, landing_error_m for
// a lob, and more; top level: false_confirmed_tracks).
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/tracking_eval.hpp"

namespace {

struct Arguments {
  std::string out = "tracking.json";
  std::string backend = "cpu";
  int threads = 2;
  std::uint64_t seed = 1;
  std::vector<std::string> sequences, files;
  bool default_physics = false;
};

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: parvis_tracking_eval [--out tracking.json] [--backend cpu|opencl|auto] [--threads N]\n"
               "                            [--seed N] [--sequence NAME]... [--sequence-file FILE.yml]...\n"
               "                            [--default-physics]\n"
               "built-in sequences:");
  for (const auto& s : parvis::sim::tracking_sequences()) std::fprintf(to, " %s", s.name.c_str());
  std::fprintf(to, "\n");
}

// Returns 0 to go on, or the exit code.
int parse(int argc, char** argv, Arguments& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "--help" || key == "-h") {
      usage(stdout);
      return -1;
    }
    if (key == "--default-physics") {
      a.default_physics = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "error: %s needs a value (or is no option)\n", key.c_str());
      usage(stderr);
      return 2;
    }
    const std::string value = argv[++i];
    try {
      if (key == "--out")
        a.out = value;
      else if (key == "--backend")
        a.backend = value;
      else if (key == "--threads")
        a.threads = std::stoi(value);
      else if (key == "--seed")
        a.seed = std::stoull(value);
      else if (key == "--sequence")
        a.sequences.push_back(value);
      else if (key == "--sequence-file")
        a.files.push_back(value);
      else {
        std::fprintf(stderr, "error: unknown option %s\n", key.c_str());
        usage(stderr);
        return 2;
      }
    } catch (const std::exception&) {
      std::fprintf(stderr, "error: %s: '%s' is not a number\n", key.c_str(), value.c_str());
      return 2;
    }
  }
  if (a.threads < 1 || a.threads > 1024) {
    std::fprintf(stderr, "error: --threads must be in [1, 1024], got %d\n", a.threads);
    return 2;
  }
  return 0;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json to_json(const parvis_examples::SequenceResult& r) {
  nlohmann::json j;
  j["name"] = r.name;
  j["frames"] = r.frames;
  j["scored_frames"] = r.scored_frames;
  j["raw_position_rmse_m"] = number_or_null(r.raw_position_rmse_m);
  j["reference_position_rmse_m"] = number_or_null(r.reference_position_rmse_m);
  j["tracker_position_rmse_m"] = number_or_null(r.tracker_position_rmse_m);
  j["tracker_ground_rmse_m"] = number_or_null(r.tracker_ground_rmse_m);
  j["tracker_velocity_rmse_mps"] = number_or_null(r.tracker_velocity_rmse_mps);
  j["reference_velocity_rmse_mps"] = number_or_null(r.reference_velocity_rmse_mps);
  j["frames_to_confirm"] = r.frames_to_confirm;
  j["ball_track_ids"] = r.ball_track_ids;
  j["hidden_s"] = r.hidden_s;
  j["coasting_rmse_m"] = number_or_null(r.coasting_rmse_m);
  if (r.landing_error_m) j["landing_error_m"] = *r.landing_error_m;
  if (r.landing_time_error_s) j["landing_time_error_s"] = *r.landing_time_error_s;
  j["obstacles"] = r.obstacles;
  j["obstacle_raw_rmse_m"] = number_or_null(r.obstacle_raw_rmse_m);
  j["obstacle_tracker_rmse_m"] = number_or_null(r.obstacle_tracker_rmse_m);
  j["obstacle_id_switches"] = r.obstacle_id_switches;
  j["detector_false_confirmed_tracks"] = r.detector_false_confirmed_tracks;
  j["injected_false_positives"] = r.injected_false_positives;
  j["false_confirmed_tracks"] = r.false_confirmed_tracks;
  return j;
}

std::string cell(double v, const char* format = "%8.3f") {
  if (!std::isfinite(v)) return "       -";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  if (const int code = parse(argc, argv, args)) return code < 0 ? 0 : code;
  try {
    const parvis::Executor ex =
        args.backend == "cpu" ? parvis::Executor::cpu(args.threads) : parvis::Executor(args.backend);
    std::vector<parvis::sim::Sequence> sequences;
    for (const auto& name : args.sequences) sequences.push_back(parvis::sim::tracking_sequence(name));
    for (const auto& file : args.files) sequences.push_back(parvis::sim::Sequence::load(file));
    if (sequences.empty()) sequences = parvis::sim::tracking_sequences();

    parvis_examples::TrackingEvalOptions options;
    options.seed = args.seed;
    std::printf("%-18s %6s %8s %8s %8s %8s %8s %7s %5s %8s %8s %6s %5s\n", "sequence", "frames", "raw_m", "seed3_m",
                "track_m", "vel_mps", "land_m", "confirm", "ids", "obst_raw", "obst_trk", "switch", "false");
    nlohmann::json json;
    json["sequences"] = nlohmann::json::array();
    int false_tracks = 0, injected = 0;
    const auto start = std::chrono::steady_clock::now();
    for (const auto& sequence : sequences) {
      const auto frames = parvis_examples::detect_sequence(ex, sequence, args.seed);
      parvis::BallTrackerConfig ball_config;
      if (!args.default_physics) ball_config.physics = parvis_examples::physics_of(sequence);
      const auto r = parvis_examples::score_sequence(sequence, frames, options, ball_config);
      false_tracks += r.false_confirmed_tracks;
      injected += r.injected_false_positives;
      std::printf("%-18s %6d %s %s %s %s %s %7d %5d %s %s %6d %5d\n", r.name.c_str(), r.frames,
                  cell(r.raw_position_rmse_m).c_str(), cell(r.reference_position_rmse_m).c_str(),
                  cell(r.tracker_position_rmse_m).c_str(), cell(r.tracker_velocity_rmse_mps).c_str(),
                  cell(r.landing_error_m.value_or(NAN)).c_str(), r.frames_to_confirm, r.ball_track_ids,
                  cell(r.obstacle_raw_rmse_m).c_str(), cell(r.obstacle_tracker_rmse_m).c_str(), r.obstacle_id_switches,
                  r.false_confirmed_tracks);
      json["sequences"].push_back(to_json(r));
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    json["false_confirmed_tracks"] = false_tracks;
    json["injected_false_positives"] = injected;
    json["backend"] = ex.description();
    json["seed"] = args.seed;
    json["ball_physics"] = args.default_physics ? "defaults" : "each sequence's";
    std::printf("false confirmed tracks from %d injected one-frame false balls: %d (%.1f s)\n", injected, false_tracks,
                seconds);
    std::ofstream out(args.out);
    out << json.dump(2) << "\n";
    if (!out) {
      std::fprintf(stderr, "error: cannot write %s\n", args.out.c_str());
      return 1;
    }
    std::printf("wrote %s\n", args.out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
