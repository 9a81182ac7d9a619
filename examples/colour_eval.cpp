// parvis_colour_eval: the colour pipeline on labelled real images, trained and tested on disjoint
// images (examples/eval/colour_eval.hpp has the method; docs/pipelines/colour-pipeline.md the
// figures).
//
//   parvis_colour_eval --data ROOT --train LIST --test LIST [--detections FILE] [--write-config DIR]
//   parvis_colour_eval --data ROOT --protocol venue|pooled|lovo|all      (ROOT/index.csv gives venues)
//   common: [--backend cpu|opencl|auto] [--limit N (images per venue, for a quick look)]; --help lists all
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>

#include "cli/command_line.hpp"
#include "eval/colour_eval.hpp"
#include "parvis/executor.hpp"

namespace {

using namespace parvis_examples;
using Images = std::vector<const LabelledImage*>;

struct Args {
  std::string data, train, test, detections, write_config, protocol, backend = "cpu";
  int limit = 0;
};

// Fills `a`; returns the exit code when the tool should stop now (--help, a mistake).
std::optional<int> parse(int argc, char** argv, Args& a) {
  parvis_cli::CommandLine cli(
      "parvis_colour_eval",
      "--data ROOT (--train LIST --test LIST [--detections FILE] [--write-config DIR] | --protocol P) [options]",
      "Trains and evaluates the colour-camera pipeline on labelled MSL images (YOLO boxes): recall, precision\n"
      "and F1 of balls and obstacles, per image list or by a protocol over the venues.");
  std::string limit;
  cli.value("--data", "ROOT", a.data, "the folder holding images/ and index.csv (msl_train)");
  cli.value("--train", "LIST", a.train, "training images, one path per line relative to ROOT");
  cli.value("--test", "LIST", a.test, "test images, the same form");
  cli.value("--detections", "FILE", a.detections, "write every test image's detections as JSON lines");
  cli.value("--write-config", "DIR", a.write_config, "write the trained colour.lut and colour.yaml there");
  cli.value("--protocol", "P", a.protocol, "venue | pooled | lovo | all, instead of --train/--test");
  cli.value("--backend", "SPEC", a.backend, "cpu | cpu:N | opencl | auto (default cpu)");
  cli.value("--limit", "N", limit, "at most N images per list (0 = all, the default)");
  if (auto code = cli.parse(argc, argv)) return code;
  if (!limit.empty())
    if (auto code = cli.integer("--limit", limit, 0, 1000000, a.limit)) return code;
  const bool lists = !a.train.empty() && !a.test.empty();
  if (a.data.empty() || lists == !a.protocol.empty()) {
    std::fprintf(stderr, "parvis_colour_eval: give --data and either --train and --test or --protocol; see --help\n");
    return 2;
  }
  return std::nullopt;
}

void print_row(const std::string& name, const parvis::MatchCounts& b, const parvis::MatchCounts& o) {
  std::printf("%-16s %5d %4d %4d  %.3f %.3f %.3f | %5d %4d %4d  %.3f %.3f %.3f\n", name.c_str(), b.true_positives,
              b.false_positives, b.false_negatives, b.recall(), b.precision(), b.f1(), o.true_positives,
              o.false_positives, o.false_negatives, o.recall(), o.precision(), o.f1());
}

void print_header(const std::string& title) {
  std::printf("\n%s\n%-16s %5s %4s %4s  %5s %5s %5s | %5s %4s %4s  %5s %5s %5s\n", title.c_str(), "venue", "ballTP",
              "FP", "FN", "R", "P", "F1", "obsTP", "FP", "FN", "R", "P", "F1");
}

// The images of a data set with venues, and their per-venue contiguous thirds.
struct Dataset {
  std::vector<LabelledImage> images;
  std::vector<std::string> venues;  // in first-seen order
  std::map<std::string, std::array<Images, 3>> thirds;
};

Dataset load_dataset(const std::string& root, int limit) {
  Dataset d;
  std::map<std::string, int> seen;
  const auto rows = read_index(root);
  d.images.reserve(rows.size());
  for (const auto& [path, venue] : rows) {
    if (limit > 0 && seen[venue] >= limit) continue;
    ++seen[venue];
    d.images.push_back(load_labelled_image(root, path));
    d.images.back().venue = venue;
    if (std::find(d.venues.begin(), d.venues.end(), venue) == d.venues.end()) d.venues.push_back(venue);
  }
  for (const auto& v : d.venues) {
    Images all;
    for (const auto& im : d.images)
      if (im.venue == v) all.push_back(&im);
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t i = k * all.size() / 3; i < (k + 1) * all.size() / 3; ++i) d.thirds[v][k].push_back(all[i]);
  }
  return d;
}

// Pixel-set counts per venue third, each computed once.
class Counts {
 public:
  Counts(const Dataset& d, const EvalOptions& o) {
    for (const auto& v : d.venues)
      for (int k = 0; k < 3; ++k) thirds_.emplace(std::make_pair(v, k), trainer_of(d.thirds.at(v)[k], o));
  }
  // sum of weight * counts over the (venue, third) pairs that pass `use`.
  template <typename Use>
  parvis::LutTrainer sum(Use use) const {
    parvis::LutTrainer t(parvis::ChannelOrder::bgr, parvis::LutBits{6, 6, 6}, parvis::pixel_set_names());
    for (const auto& [key, trainer] : thirds_) {
      const double w = use(key.first, key.second);
      if (w > 0) t.add(trainer, w);
    }
    return t;
  }

 private:
  std::map<std::pair<std::string, int>, parvis::LutTrainer> thirds_;
};

struct Tally {
  std::map<std::string, parvis::MatchCounts> balls, obstacles;
  void add(const Images& test, const SplitResult& r) {
    for (std::size_t i = 0; i < test.size(); ++i) {
      balls[test[i]->venue] += r.balls[i];
      obstacles[test[i]->venue] += r.obstacles[i];
    }
  }
  void print(const std::string& title, const std::vector<std::string>& venues) const {
    print_header(title);
    parvis::MatchCounts b, o;
    for (const auto& v : venues) {
      const auto bi = balls.find(v);
      const auto oi = obstacles.find(v);
      if (bi == balls.end()) continue;
      print_row(v, bi->second, oi->second);
      b += bi->second;
      o += oi->second;
    }
    print_row("all", b, o);
  }
};

constexpr double venue_prior = 0.2;  // other venues' counts in a venue's table

Images concat(std::initializer_list<const Images*> parts) {
  Images out;
  for (const Images* p : parts) out.insert(out.end(), p->begin(), p->end());
  return out;
}

// Per-venue tables, 3-fold inside each venue. Inner groups are the two training thirds; the scorer
// also learns from every other venue's images, each cross-fitted with its own venue's tables (whose
// prior leaves out the venue under test), but only the venue's own training images choose the threshold.
void protocol_venue(const parvis::Executor& ex, const Dataset& d, const Counts& counts, const EvalOptions& o) {
  Tally tally;
  for (const auto& v : d.venues) {
    std::vector<std::vector<ImageCandidates>> extra_candidates;
    std::vector<Images> extra_images;
    for (const auto& u : d.venues) {
      if (u == v) continue;
      for (int t = 0; t < 3; ++t) {
        const parvis::Lut table = parvis::colour_table(counts.sum([&](const std::string& w, int k) {
          if (w == u) return k != t ? 1.0 : 0.0;
          return w == v ? 0.0 : venue_prior;
        }),
                                                       o.table);
        extra_images.push_back(d.thirds.at(u)[static_cast<std::size_t>(t)]);
        extra_candidates.push_back(extract(ex, table, extra_images.back(), o));
      }
    }
    for (int k = 0; k < 3; ++k) {
      const Images& test = d.thirds.at(v)[static_cast<std::size_t>(k)];
      std::vector<TrainingImage> training;
      std::vector<std::vector<ImageCandidates>> inner(2);
      int group = 0;
      for (int j = 0; j < 3; ++j) {
        if (j == k) continue;
        const int other = 3 - j - k;  // the remaining training third
        const parvis::Lut table = parvis::colour_table(counts.sum([&](const std::string& w, int t) {
          if (w == v) return t == other ? 1.0 : 0.0;
          return venue_prior;
        }),
                                                       o.table);
        const Images& members = d.thirds.at(v)[static_cast<std::size_t>(j)];
        inner[static_cast<std::size_t>(group)] = extract(ex, table, members, o);
        for (std::size_t i = 0; i < members.size(); ++i)
          training.push_back({members[i], &inner[static_cast<std::size_t>(group)][i], group, true});
        ++group;
      }
      for (std::size_t e = 0; e < extra_images.size(); ++e)
        for (std::size_t i = 0; i < extra_images[e].size(); ++i)
          training.push_back({extra_images[e][i], &extra_candidates[e][i], 2 + static_cast<int>(e / 3), false});
      const parvis::Lut table = parvis::colour_table(counts.sum([&](const std::string& w, int t) {
        if (w == v) return t != k ? 1.0 : 0.0;
        return venue_prior;
      }),
                                                     o.table);
      const auto test_candidates = extract(ex, table, test, o);
      const auto balls = train_key(training, Key::ball, o);
      const auto obstacles = train_key(training, Key::obstacle, o);
      tally.add(test, judge_split(test, test_candidates, balls, obstacles, o));
      std::fprintf(stderr, "venue %s fold %d: ball threshold %.2f (train F1 %.3f), obstacle %.2f (%.3f)\n", v.c_str(),
                   k, balls.threshold, balls.train_f1, obstacles.threshold, obstacles.train_f1);
    }
  }
  tally.print("per-venue table, 3-fold inside each venue", d.venues);
}

// One table for every venue: fold k tests third k of every venue.
void protocol_pooled(const parvis::Executor& ex, const Dataset& d, const Counts& counts, const EvalOptions& o) {
  Tally tally;
  for (int k = 0; k < 3; ++k) {
    Images test;
    for (const auto& v : d.venues) test = concat({&test, &d.thirds.at(v)[static_cast<std::size_t>(k)]});
    std::vector<TrainingImage> training;
    std::vector<std::vector<ImageCandidates>> inner(2);
    int group = 0;
    for (int j = 0; j < 3; ++j) {
      if (j == k) continue;
      const int other = 3 - j - k;
      const parvis::Lut table =
          parvis::colour_table(counts.sum([&](const std::string&, int t) { return t == other ? 1.0 : 0.0; }), o.table);
      Images members;
      for (const auto& v : d.venues) members = concat({&members, &d.thirds.at(v)[static_cast<std::size_t>(j)]});
      inner[static_cast<std::size_t>(group)] = extract(ex, table, members, o);
      for (std::size_t i = 0; i < members.size(); ++i)
        training.push_back({members[i], &inner[static_cast<std::size_t>(group)][i], group, true});
      ++group;
    }
    const parvis::Lut table =
        parvis::colour_table(counts.sum([&](const std::string&, int t) { return t != k ? 1.0 : 0.0; }), o.table);
    const auto test_candidates = extract(ex, table, test, o);
    const auto balls = train_key(training, Key::ball, o);
    const auto obstacles = train_key(training, Key::obstacle, o);
    tally.add(test, judge_split(test, test_candidates, balls, obstacles, o));
    std::fprintf(stderr, "pooled fold %d: ball threshold %.2f (train F1 %.3f), obstacle %.2f (%.3f)\n", k,
                 balls.threshold, balls.train_f1, obstacles.threshold, obstacles.train_f1);
  }
  tally.print("one table for all venues, 3-fold", d.venues);
}

// Train on five venues, test on the sixth; the inner groups are the training venues.
void protocol_lovo(const parvis::Executor& ex, const Dataset& d, const Counts& counts, const EvalOptions& o) {
  Tally tally;
  for (const auto& v : d.venues) {
    Images test = concat({&d.thirds.at(v)[0], &d.thirds.at(v)[1], &d.thirds.at(v)[2]});
    std::vector<TrainingImage> training;
    std::vector<std::vector<ImageCandidates>> inner;
    std::vector<Images> members;
    int group = 0;
    for (const auto& u : d.venues) {
      if (u == v) continue;
      const parvis::Lut table = parvis::colour_table(
          counts.sum([&](const std::string& w, int) { return w != u && w != v ? 1.0 : 0.0; }), o.table);
      members.push_back(concat({&d.thirds.at(u)[0], &d.thirds.at(u)[1], &d.thirds.at(u)[2]}));
      inner.push_back(extract(ex, table, members.back(), o));
      ++group;
    }
    for (std::size_t g = 0; g < members.size(); ++g)
      for (std::size_t i = 0; i < members[g].size(); ++i)
        training.push_back({members[g][i], &inner[g][i], static_cast<int>(g), true});
    const parvis::Lut table =
        parvis::colour_table(counts.sum([&](const std::string& w, int) { return w != v ? 1.0 : 0.0; }), o.table);
    const auto test_candidates = extract(ex, table, test, o);
    const auto balls = train_key(training, Key::ball, o);
    const auto obstacles = train_key(training, Key::obstacle, o);
    tally.add(test, judge_split(test, test_candidates, balls, obstacles, o));
    std::fprintf(stderr, "left out %s: ball threshold %.2f (train F1 %.3f), obstacle %.2f (%.3f)\n", v.c_str(),
                 balls.threshold, balls.train_f1, obstacles.threshold, obstacles.train_f1);
  }
  tally.print("leave one venue out", d.venues);
}

int run_lists(const parvis::Executor& ex, const Args& a, const EvalOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<LabelledImage> train_images, test_images;
  for (const auto& p : read_list(a.train)) train_images.push_back(load_labelled_image(a.data, p));
  for (const auto& p : read_list(a.test)) test_images.push_back(load_labelled_image(a.data, p));
  Images train, test;
  for (const auto& im : train_images) train.push_back(&im);
  for (const auto& im : test_images) test.push_back(&im);
  parvis::Lut table;
  const SplitResult r = run_list_split(ex, train, test, o, &table);
  parvis::MatchCounts b, ob;
  for (std::size_t i = 0; i < test.size(); ++i) {
    b += r.balls[i];
    ob += r.obstacles[i];
  }
  print_header("train " + a.train + " (" + std::to_string(train.size()) + " images), test " + a.test + " (" +
               std::to_string(test.size()) + ")");
  print_row("test", b, ob);
  std::printf("thresholds: ball %.2f (train F1 %.3f), obstacle %.2f (train F1 %.3f)\n", r.ball_scorer.threshold,
              r.ball_scorer.train_f1, r.obstacle_scorer.threshold, r.obstacle_scorer.train_f1);
  if (!a.detections.empty()) {
    std::ofstream out(a.detections);
    for (std::size_t i = 0; i < test.size(); ++i)
      out << detections_json(test[i]->path, r.ball_detections[i], r.obstacle_detections[i]) << "\n";
    if (!out) parvis::detail::throw_error("colour_eval: cannot write '" + a.detections + "'");
  }
  if (!a.write_config.empty()) {
    parvis::ColourDetectorConfig config = o.detector;
    config.ball.model = r.ball_scorer.model;
    config.ball.threshold = r.ball_scorer.threshold;
    config.obstacles.model = r.obstacle_scorer.model;
    config.obstacles.threshold = r.obstacle_scorer.threshold;
    config.profile = true;
    table.save(a.write_config + "/colour.lut");
    std::ofstream(a.write_config + "/colour.yaml") << config.to_yaml();
    std::printf("wrote %s/colour.lut and %s/colour.yaml\n", a.write_config.c_str(), a.write_config.c_str());
  }
  std::printf("time %.1f s for %zu images\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), train.size() + test.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) try {
  Args a;
  if (const auto code = parse(argc, argv, a)) return *code;
  const std::set<std::string> known{"venue", "pooled", "lovo", "all"};
  if (!a.protocol.empty() && !known.count(a.protocol)) {
    std::fprintf(stderr, "parvis_colour_eval: --protocol takes venue, pooled, lovo or all, got '%s'\n",
                 a.protocol.c_str());
    return 2;
  }
  const parvis::Executor ex(a.backend);
  std::printf("backend: %s\n", ex.description().c_str());
  const EvalOptions options;
  if (a.protocol.empty()) return run_lists(ex, a, options);
  const auto t0 = std::chrono::steady_clock::now();
  const Dataset d = load_dataset(a.data, a.limit);
  const Counts counts(d, options);
  std::printf("%zu images, %zu venues\n", d.images.size(), d.venues.size());
  if (a.protocol == "venue" || a.protocol == "all") protocol_venue(ex, d, counts, options);
  if (a.protocol == "pooled" || a.protocol == "all") protocol_pooled(ex, d, counts, options);
  if (a.protocol == "lovo" || a.protocol == "all") protocol_lovo(ex, d, counts, options);
  std::printf("time %.0f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "parvis_colour_eval: %s\n", e.what());
  return 1;
}
