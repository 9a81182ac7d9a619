#include "parvis/boosted_trees.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include "parvis/error.hpp"
#include "runtime/cpu/tsan_annotations.hpp"

namespace parvis {

namespace {

// tbb::parallel_for with a static split, as the CPU backend's loops (the auto partitioner's
// stealing flags live in oneTBB's uninstrumented code).
//
// Under ThreadSanitizer the chunks run one after the other on the calling thread. Debian's oneTBB
// is not instrumented, and fork/join annotations around the loop were not enough here: after a
// chunk's last release, oneTBB's header code still decrements the loop's completion counter, which
// lives in the caller's stack frame; TSan never sees the uninstrumented wait that orders that write
// before the caller reuses the stack, and reported it as a race once in several CI runs
// (BoostedTrees.LearnsXor). The training's arithmetic is the same either way; the CPU backend's
// loops, with their own arenas, stay threaded under TSan.
template <typename Range, typename Body>
void parallel_for_each_chunk(const Range& range, const Body& body) {
#ifdef PARVIS_TSAN
  body(range);
#else
  tbb::parallel_for(
      range, [&](const Range& r) { body(r); }, tbb::static_partitioner());
#endif
}

template <typename Body>
void parallel_for_index(int first, int last, const Body& body) {
  parallel_for_each_chunk(tbb::blocked_range<int>(first, last), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i < r.end(); ++i) body(i);
  });
}

using detail::require;
using detail::require_field;

constexpr const char* kTrain = "BoostedTrees::train";
constexpr const char* kFromText = "BoostedTrees::from_text";
constexpr const char* kHeader = "parvis_boosted_trees";
constexpr int kFormatVersion = 1;
// from_text's bounds: what train can produce (options' ranges), and a column count far above any
// feature vector, so that a hostile header cannot make the reader allocate or loop without bound.
constexpr int kMaxTrees = 10000;
constexpr int kMaxSplits = 1023;
constexpr int kMaxColumns = 1 << 20;
// sklearn's min_hessian_to_split: a child whose rows are all predicted with certainty has no
// curvature left, and its Newton step would be 0 / 0 when l2 is 0.
constexpr double kMinChildHessian = 1e-3;

// ---------------------------------------------------------------------------------------------
// Binning: each feature's values are cut once, before the first tree, into at most max_bins bins
// by thresholds that lie halfway between neighbouring distinct values; NaN takes the bin after the
// last value bin. bin(v) = number of thresholds < v, so bin(v) <= b exactly when v <= threshold[b]:
// a split found on bins is the same split on raw values.

float halfway(float a, float b) {
  // In double the sum of two finite floats is exact enough that the halfway point rounds to a
  // float in [a, b]; if it rounds up to b, b would go left with a, so a itself separates them.
  const float m = static_cast<float>((static_cast<double>(a) + static_cast<double>(b)) * 0.5);
  return m < b ? m : a;
}

std::vector<float> feature_thresholds(std::vector<float>& values, int max_bins) {
  std::sort(values.begin(), values.end());
  std::vector<float> distinct;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (distinct.empty() || values[i] != distinct.back()) distinct.push_back(values[i]);
  std::vector<float> thresholds;
  if (distinct.size() <= static_cast<std::size_t>(max_bins)) {
    for (std::size_t i = 0; i + 1 < distinct.size(); ++i) thresholds.push_back(halfway(distinct[i], distinct[i + 1]));
    return thresholds;
  }
  // Quantiles of the rows (not of the distinct values), each cut just above the quantile's value.
  const std::size_t n = values.size();
  for (int k = 1; k < max_bins; ++k) {
    const float q = values[(static_cast<std::size_t>(k) * n) / static_cast<std::size_t>(max_bins)];
    const auto next = std::upper_bound(distinct.begin(), distinct.end(), q);
    if (next == distinct.end()) break;
    const float t = halfway(q, *next);
    if (thresholds.empty() || t > thresholds.back()) thresholds.push_back(t);
  }
  return thresholds;
}

// ---------------------------------------------------------------------------------------------
// Training state.

struct Cell {
  double g = 0.0;
  double h = 0.0;
  std::int64_t count = 0;
};

struct GradHess {
  double g;
  double h;
};

struct Split {
  double gain = 0.0;  // > 0 when found
  int feature = -1;
  int bin = -1;  // value bins 0..bin go left; bin == bins of the feature - 1 means "all values left, NaN right"
  bool nan_left = false;
  Cell left;
  Cell right;
  bool found() const { return feature >= 0; }
};

// A leaf of the tree being grown: its rows are order[begin, end).
struct OpenLeaf {
  std::int64_t begin = 0;
  std::int64_t end = 0;
  Cell sum;
  int depth = 0;
  int hist = -1;  // histogram buffer, -1 when none is held
  Split best;
  std::int32_t slot_node = -1;  // the split whose child[slot_side] this leaf is, -1 for the root
  int slot_side = 0;
};

struct TrainedTree {
  struct RawNode {
    int feature;
    float threshold;
    bool nan_left;
    std::int32_t child[2];
  };
  std::vector<RawNode> nodes;
  std::vector<double> leaves;
  std::int32_t root = ~0;
};

class Trainer {
 public:
  Trainer(const std::vector<float>& features, int columns, const std::vector<std::uint8_t>& labels,
          const std::vector<float>& weights, const BoostedTreesOptions& options)
      : options_(options), columns_(columns) {
    const std::size_t all_rows = labels.size();
    // Rows of weight 0 are left out before anything is computed from the data, so that they
    // cannot change a bin edge, a count of min_samples_leaf or a sum: the model is the one trained
    // without them.
    std::vector<std::size_t> kept;
    kept.reserve(all_rows);
    for (std::size_t r = 0; r < all_rows; ++r)
      if (weights.empty() || weights[r] > 0.0f) kept.push_back(r);
    rows_ = static_cast<std::int64_t>(kept.size());
    label_.resize(kept.size());
    weight_.resize(kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i) {
      label_[i] = labels[kept[i]];
      weight_[i] = weights.empty() ? 1.0 : static_cast<double>(weights[kept[i]]);
    }

    bins_.resize(static_cast<std::size_t>(columns) * kept.size());
    thresholds_.resize(static_cast<std::size_t>(columns));
    value_bins_.resize(static_cast<std::size_t>(columns));
    offset_.resize(static_cast<std::size_t>(columns) + 1);
    parallel_for_index(0, columns, [&](int f) {
      std::vector<float> values;
      values.reserve(kept.size());
      for (std::size_t i = 0; i < kept.size(); ++i) {
        const float v = features[kept[i] * static_cast<std::size_t>(columns) + static_cast<std::size_t>(f)];
        if (!std::isnan(v)) values.push_back(v);
      }
      std::vector<float>& t = thresholds_[static_cast<std::size_t>(f)];
      t = feature_thresholds(values, options.max_bins);
      const int value_bins = static_cast<int>(t.size()) + 1;
      value_bins_[static_cast<std::size_t>(f)] = value_bins;
      for (std::size_t i = 0; i < kept.size(); ++i) {
        const float v = features[kept[i] * static_cast<std::size_t>(columns) + static_cast<std::size_t>(f)];
        bins_[i * static_cast<std::size_t>(columns) + static_cast<std::size_t>(f)] =
            std::isnan(v) ? static_cast<std::uint8_t>(value_bins)
                          : static_cast<std::uint8_t>(std::lower_bound(t.begin(), t.end(), v) - t.begin());
      }
    });
    offset_[0] = 0;
    for (int f = 0; f < columns; ++f)
      offset_[static_cast<std::size_t>(f) + 1] = offset_[static_cast<std::size_t>(f)] + value_bins_[f] + 1;
    order_.resize(kept.size());
    scratch_.resize(kept.size());
    grad_.resize(kept.size());
    ordered_.resize(kept.size());
    raw_.resize(kept.size());
  }

  double base_score() {
    double positive = 0.0, total = 0.0;
    for (std::int64_t i = 0; i < rows_; ++i) {
      total += weight_[i];
      if (label_[i]) positive += weight_[i];
    }
    const double p = positive / total;
    base_ = std::log(p / (1.0 - p));
    std::fill(raw_.begin(), raw_.end(), base_);
    return base_;
  }

  TrainedTree grow_tree() {
    for (std::int64_t i = 0; i < rows_; ++i) {
      const double p = 1.0 / (1.0 + std::exp(-raw_[i]));
      const double w = weight_[i];
      grad_[i] = GradHess{w * (p - (label_[i] ? 1.0 : 0.0)), w * p * (1.0 - p)};
    }
    for (std::int64_t i = 0; i < rows_; ++i) order_[i] = static_cast<std::int32_t>(i);
    free_hists_.clear();
    for (int i = 0; i < static_cast<int>(hists_.size()); ++i) free_hists_.push_back(i);

    TrainedTree tree;
    tree.nodes.reserve(static_cast<std::size_t>(options_.max_leaf_nodes));
    std::vector<OpenLeaf> open;
    open.reserve(static_cast<std::size_t>(options_.max_leaf_nodes));
    OpenLeaf root;
    root.begin = 0;
    root.end = rows_;
    root.depth = 0;
    root.hist = take_hist();
    for (std::int64_t i = 0; i < rows_; ++i) {
      root.sum.g += grad_[i].g;
      root.sum.h += grad_[i].h;
    }
    root.sum.count = rows_;
    gather(root);
    parallel_for_index(0, blocks(), [&](int block) { accumulate(root, block); });
    if (splittable(root)) root.best = best_split(root);
    open.push_back(root);

    while (static_cast<int>(open.size()) < options_.max_leaf_nodes) {
      int pick = -1;
      for (int i = 0; i < static_cast<int>(open.size()); ++i)
        if (open[i].best.found() && (pick < 0 || open[i].best.gain > open[pick].best.gain)) pick = i;
      if (pick < 0) break;
      OpenLeaf parent = open[pick];
      const Split s = parent.best;
      const int node_index = static_cast<int>(tree.nodes.size());
      tree.nodes.push_back(TrainedTree::RawNode{s.feature,
                                                s.bin + 1 >= value_bins_[s.feature]
                                                    ? std::numeric_limits<float>::infinity()
                                                    : thresholds_[s.feature][static_cast<std::size_t>(s.bin)],
                                                s.nan_left,
                                                {0, 0}});
      if (parent.slot_node >= 0)
        tree.nodes[static_cast<std::size_t>(parent.slot_node)].child[parent.slot_side] = node_index;
      else
        tree.root = node_index;

      // Stable partition: each child keeps its rows in ascending order, so that every sum runs in
      // the same order on every run.
      const std::uint8_t* column = bins_.data() + s.feature;
      const std::size_t stride = static_cast<std::size_t>(columns_);
      const int nan_bin = value_bins_[s.feature];
      std::int64_t l = parent.begin, r = 0;
      for (std::int64_t k = parent.begin; k < parent.end; ++k) {
        const std::int32_t i = order_[k];
        const int b = column[static_cast<std::size_t>(i) * stride];
        const bool go_left = b == nan_bin ? s.nan_left : b <= s.bin;
        if (go_left)
          order_[l++] = i;
        else
          scratch_[r++] = i;
      }
      std::copy(scratch_.begin(), scratch_.begin() + r, order_.begin() + l);

      OpenLeaf left, right;
      left.begin = parent.begin;
      left.end = l;
      right.begin = l;
      right.end = parent.end;
      left.sum = s.left;
      right.sum = s.right;
      left.depth = right.depth = parent.depth + 1;
      left.slot_node = right.slot_node = node_index;
      left.slot_side = 0;
      right.slot_side = 1;
      // Histogram subtraction: only the child with fewer rows is summed; the other is the parent's
      // histogram minus it, computed in the parent's buffer.
      const bool left_small = (left.end - left.begin) <= (right.end - right.begin);
      OpenLeaf& small = left_small ? left : right;
      OpenLeaf& large = left_small ? right : left;
      small.hist = take_hist();
      large.hist = parent.hist;
      const bool split_small = splittable(small), split_large = splittable(large);
      std::vector<Split> best_small(static_cast<std::size_t>(columns_)), best_large(static_cast<std::size_t>(columns_));
      gather(small);
      parallel_for_index(0, blocks(), [&](int block) {
        accumulate(small, block);
        for (int f = block * kBlock; f < std::min(columns_, (block + 1) * kBlock); ++f) {
          const Cell* sc = hists_[small.hist].data() + offset_[f];
          Cell* lc = hists_[large.hist].data() + offset_[f];
          for (int b = 0; b <= value_bins_[f]; ++b) {
            lc[b].g -= sc[b].g;
            lc[b].h -= sc[b].h;
            lc[b].count -= sc[b].count;
          }
          if (split_small) best_small[static_cast<std::size_t>(f)] = feature_split(small, f);
          if (split_large) best_large[static_cast<std::size_t>(f)] = feature_split(large, f);
        }
      });
      small.best = reduce(best_small);
      large.best = reduce(best_large);
      // A leaf that cannot split gives its buffer back at once, so that the buffers held stay few.
      for (OpenLeaf* c : {&small, &large})
        if (!c->best.found()) {
          free_hists_.push_back(c->hist);
          c->hist = -1;
        }
      open[static_cast<std::size_t>(pick)] = left;
      open.insert(open.begin() + pick + 1, right);
    }

    // Leaves are numbered left to right; their Newton steps move the training scores.
    tree.leaves.reserve(open.size());
    for (const OpenLeaf& leaf : open) {
      const double denominator = leaf.sum.h + options_.l2;
      const double value = denominator > 0.0 ? -options_.learning_rate * leaf.sum.g / denominator : 0.0;
      const std::int32_t leaf_index = static_cast<std::int32_t>(tree.leaves.size());
      tree.leaves.push_back(value);
      if (leaf.slot_node >= 0)
        tree.nodes[static_cast<std::size_t>(leaf.slot_node)].child[leaf.slot_side] = ~leaf_index;
      else
        tree.root = ~leaf_index;
      for (std::int64_t k = leaf.begin; k < leaf.end; ++k) raw_[order_[k]] += value;
    }
    return tree;
  }

 private:
  // Features are summed kBlock at a time: one pass over a leaf's rows reads each row's bins from
  // one cache line (bins are row-major) and updates kBlock histograms, and a block is a task.
  static constexpr int kBlock = 4;
  int blocks() const { return (columns_ + kBlock - 1) / kBlock; }

  // The leaf's gradients in its row order, so that each block reads them sequentially.
  void gather(const OpenLeaf& leaf) {
    for (std::int64_t k = leaf.begin; k < leaf.end; ++k) ordered_[k - leaf.begin] = grad_[order_[k]];
  }

  // The histogram of one block of features over the leaf's rows, in row order: the same sums,
  // bit for bit, however the blocks are spread over threads.
  void accumulate(const OpenLeaf& leaf, int block) {
    const int f0 = block * kBlock;
    const int width = std::min(columns_, f0 + kBlock) - f0;
    Cell* cells[kBlock];
    for (int j = 0; j < width; ++j) {
      cells[j] = hists_[leaf.hist].data() + offset_[f0 + j];
      std::fill(cells[j], cells[j] + value_bins_[f0 + j] + 1, Cell{});
    }
    const std::size_t stride = static_cast<std::size_t>(columns_);
    const std::uint8_t* bins = bins_.data() + f0;
    for (std::int64_t k = leaf.begin; k < leaf.end; ++k) {
      const std::uint8_t* row = bins + static_cast<std::size_t>(order_[k]) * stride;
      const GradHess gh = ordered_[k - leaf.begin];
      for (int j = 0; j < width; ++j) {
        Cell& c = cells[j][row[j]];
        c.g += gh.g;
        c.h += gh.h;
        ++c.count;
      }
    }
  }

  int take_hist() {
    if (!free_hists_.empty()) {
      const int h = free_hists_.back();
      free_hists_.pop_back();
      return h;
    }
    hists_.emplace_back(static_cast<std::size_t>(offset_.back()));
    return static_cast<int>(hists_.size()) - 1;
  }

  bool splittable(const OpenLeaf& leaf) const {
    return leaf.end - leaf.begin >= 2 * static_cast<std::int64_t>(options_.min_samples_leaf) &&
           (options_.max_depth == 0 || leaf.depth < options_.max_depth);
  }

  double score(const Cell& c) const { return c.g * c.g / (c.h + options_.l2); }

  bool admissible(const Cell& left, const Cell& right) const {
    return left.count >= options_.min_samples_leaf && right.count >= options_.min_samples_leaf &&
           left.h >= kMinChildHessian && right.h >= kMinChildHessian;
  }

  // The best split of one feature: value bins 0..b left, NaN left or right, strictly better gains
  // only, so that ties go to the lowest bin and to "NaN right".
  Split feature_split(const OpenLeaf& leaf, int f) const {
    const Cell* cells = hists_[leaf.hist].data() + offset_[f];
    const int value_bins = value_bins_[f];
    const Cell& nan = cells[value_bins];
    const Cell& total = leaf.sum;
    const double parent_score = score(total);
    Split best;
    auto consider = [&](const Cell& left, int bin, bool nan_left) {
      const Cell right{total.g - left.g, total.h - left.h, total.count - left.count};
      if (!admissible(left, right)) return;
      const double gain = score(left) + score(right) - parent_score;
      if (gain > best.gain) {
        best.gain = gain;
        best.feature = f;
        best.bin = bin;
        best.nan_left = nan_left;
        best.left = left;
        best.right = right;
      }
    };
    Cell acc;
    for (int b = 0; b + 1 < value_bins; ++b) {
      acc.g += cells[b].g;
      acc.h += cells[b].h;
      acc.count += cells[b].count;
      if (nan.count > 0) {
        consider(acc, b, false);
        consider(Cell{acc.g + nan.g, acc.h + nan.h, acc.count + nan.count}, b, true);
      } else {
        // No NaN here in training: at prediction NaN goes where most of the rows went.
        const std::int64_t right_count = total.count - acc.count;
        consider(acc, b, acc.count >= right_count);
      }
    }
    if (nan.count > 0) {
      acc.g += cells[value_bins - 1].g;
      acc.h += cells[value_bins - 1].h;
      acc.count += cells[value_bins - 1].count;
      consider(acc, value_bins - 1, false);
    }
    return best;
  }

  Split best_split(const OpenLeaf& leaf) const {
    std::vector<Split> per_feature(static_cast<std::size_t>(columns_));
    parallel_for_index(0, columns_, [&](int f) { per_feature[static_cast<std::size_t>(f)] = feature_split(leaf, f); });
    return reduce(per_feature);
  }

  // Lowest feature wins ties: the same split whichever thread found it first.
  static Split reduce(const std::vector<Split>& per_feature) {
    Split best;
    for (const Split& s : per_feature)
      if (s.found() && (!best.found() || s.gain > best.gain)) best = s;
    return best;
  }

  const BoostedTreesOptions& options_;
  int columns_;
  std::int64_t rows_ = 0;
  double base_ = 0.0;
  std::vector<std::uint8_t> label_;
  std::vector<double> weight_;
  std::vector<std::uint8_t> bins_;  // row-major: bins_[i * columns + f]
  std::vector<std::vector<float>> thresholds_;
  std::vector<int> value_bins_;
  std::vector<int> offset_;  // feature f's cells in a histogram: offset_[f] .. offset_[f + 1] (NaN last)
  std::vector<std::int32_t> order_;
  std::vector<std::int32_t> scratch_;
  std::vector<GradHess> grad_;
  std::vector<GradHess> ordered_;
  std::vector<double> raw_;
  std::vector<std::vector<Cell>> hists_;
  std::vector<int> free_hists_;
};

// ---------------------------------------------------------------------------------------------
// Text.

void append_number(std::string& out, double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, result.ptr);
}

void append_number(std::string& out, float v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, result.ptr);
}

void append_number(std::string& out, long long v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, result.ptr);
}

void append_child(std::string& out, std::int32_t child) {
  out += child >= 0 ? 'n' : 'l';
  append_number(out, static_cast<long long>(child >= 0 ? child : ~child));
}

[[noreturn]] void text_error(std::size_t line, const std::string& problem) {
  detail::throw_error(std::string(kFromText) + ": line " + std::to_string(line) + " " + problem);
}

// The reader's view of one line: whitespace-separated tokens, consumed in order.
class LineReader {
 public:
  LineReader(std::string_view line, std::size_t number) : line_(line), number_(number) {}

  std::size_t number() const { return number_; }

  bool at_end() {
    skip_space();
    return pos_ >= line_.size();
  }

  std::string_view token(const char* what) {
    skip_space();
    if (pos_ >= line_.size()) fail(std::string("ends where ") + what + " should be");
    const std::size_t start = pos_;
    while (pos_ < line_.size() && line_[pos_] != ' ' && line_[pos_] != '\t') ++pos_;
    return line_.substr(start, pos_ - start);
  }

  void keyword(const char* word) {
    const std::string_view t = token(word);
    if (t != word) fail(std::string("has '") + printable(t) + "' where '" + word + "' should be");
  }

  long long integer(const char* what, long long lo, long long hi) {
    const std::string_view t = token(what);
    long long v = 0;
    const auto result = std::from_chars(t.data(), t.data() + t.size(), v);
    if (result.ec != std::errc() || result.ptr != t.data() + t.size())
      fail(std::string(what) + " '" + printable(t) + "' is not an integer");
    if (v < lo || v > hi)
      fail(std::string(what) + " " + std::to_string(v) + " is outside " + std::to_string(lo) + ".." +
           std::to_string(hi));
    return v;
  }

  template <typename T>
  T real(const char* what, bool finite_only) {
    const std::string_view t = token(what);
    T v{};
    const auto result = std::from_chars(t.data(), t.data() + t.size(), v);
    if (result.ec != std::errc() || result.ptr != t.data() + t.size())
      fail(std::string(what) + " '" + printable(t) + "' is not a number");
    if (std::isnan(v)) fail(std::string(what) + " is NaN");
    if (finite_only && !std::isfinite(v)) fail(std::string(what) + " is not finite");
    return v;
  }

  // A child: n<k> (split k of this tree) or l<k> (leaf k), checked against the tree's sizes.
  std::int32_t child(int splits, int leaves) {
    const std::string_view t = token("a child");
    if (t.size() < 2 || (t[0] != 'n' && t[0] != 'l'))
      fail("child '" + printable(t) + "' is neither n<split> nor l<leaf>");
    long long v = 0;
    const auto result = std::from_chars(t.data() + 1, t.data() + t.size(), v);
    if (result.ec != std::errc() || result.ptr != t.data() + t.size() || v < 0)
      fail("child '" + printable(t) + "' has no valid index");
    if (t[0] == 'n') {
      if (v >= splits) fail("child '" + printable(t) + "' names a split the tree does not have");
      return static_cast<std::int32_t>(v);
    }
    if (v >= leaves) fail("child '" + printable(t) + "' names a leaf the tree does not have");
    return ~static_cast<std::int32_t>(v);
  }

  [[noreturn]] void fail(const std::string& problem) const { text_error(number_, problem); }

 private:
  // A token quoted back in a message: at most 32 characters, anything unprintable as '?'.
  static std::string printable(std::string_view t) {
    std::string s;
    for (std::size_t i = 0; i < t.size() && i < 32; ++i) {
      const unsigned char c = static_cast<unsigned char>(t[i]);
      s += (c >= 0x20 && c < 0x7f && c != '\'' && c != '"' && c != '\\') ? static_cast<char>(c) : '?';
    }
    if (t.size() > 32) s += "...";
    return s;
  }

  void skip_space() {
    while (pos_ < line_.size() && (line_[pos_] == ' ' || line_[pos_] == '\t')) ++pos_;
  }

  std::string_view line_;
  std::size_t number_;
  std::size_t pos_ = 0;
};

}  // namespace

// ---------------------------------------------------------------------------------------------

void BoostedTreesOptions::validate(const char* function, const char* prefix) const {
  require_field(trees >= 1 && trees <= kMaxTrees, function, prefix, "trees",
                [&] { return "must be in 1..10000, got " + std::to_string(trees); });
  require_field(learning_rate > 0.0 && learning_rate <= 1.0, function, prefix, "learning_rate",
                [&] { return "must be in (0, 1], got " + std::to_string(learning_rate); });
  require_field(max_leaf_nodes >= 2 && max_leaf_nodes <= kMaxSplits + 1, function, prefix, "max_leaf_nodes",
                [&] { return "must be in 2..1024, got " + std::to_string(max_leaf_nodes); });
  require_field(min_samples_leaf >= 1, function, prefix, "min_samples_leaf",
                [&] { return "must be >= 1, got " + std::to_string(min_samples_leaf); });
  require_field(l2 >= 0.0 && std::isfinite(l2), function, prefix, "l2",
                [&] { return "must be finite and >= 0, got " + std::to_string(l2); });
  require_field(max_bins >= 2 && max_bins <= 255, function, prefix, "max_bins",
                [&] { return "must be in 2..255, got " + std::to_string(max_bins); });
  require_field(max_depth >= 0, function, prefix, "max_depth",
                [&] { return "must be >= 0 (0 = unlimited), got " + std::to_string(max_depth); });
}

BoostedTrees BoostedTrees::train(const std::vector<float>& features, int columns,
                                 const std::vector<std::uint8_t>& labels, const BoostedTreesOptions& options,
                                 const std::vector<float>& weights) try {
  options.validate(kTrain);
  require(columns >= 1 && columns <= kMaxColumns, kTrain, "columns",
          [&] { return "must be in 1..1048576, got " + std::to_string(columns); });
  require(!labels.empty(), kTrain, "labels", "is empty");
  require(labels.size() < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()), kTrain, "labels",
          "has 2^31 - 1 rows or more");
  const std::size_t rows = labels.size();
  require(features.size() / static_cast<std::size_t>(columns) == rows &&
              features.size() % static_cast<std::size_t>(columns) == 0,
          kTrain, "features", [&] {
            return "has " + std::to_string(features.size()) + " values, but labels has " + std::to_string(rows) +
                   " rows of " + std::to_string(columns) + " columns";
          });
  for (std::size_t r = 0; r < rows; ++r)
    require(labels[r] <= 1, kTrain, "labels",
            [&] { return "must be 0 or 1, got " + std::to_string(labels[r]) + " in row " + std::to_string(r); });
  require(weights.empty() || weights.size() == rows, kTrain, "weights", [&] {
    return "has " + std::to_string(weights.size()) + " values, but there are " + std::to_string(rows) + " rows";
  });
  for (std::size_t r = 0; r < weights.size(); ++r)
    require(std::isfinite(weights[r]) && weights[r] >= 0.0f, kTrain, "weights", [&] {
      return "must be finite and >= 0, got " + std::to_string(weights[r]) + " in row " + std::to_string(r);
    });
  for (std::size_t i = 0; i < features.size(); ++i)
    require(!std::isinf(features[i]), kTrain, "features", [&] {
      return "has an infinite value in row " + std::to_string(i / static_cast<std::size_t>(columns)) + ", column " +
             std::to_string(i % static_cast<std::size_t>(columns)) + " (finite or NaN only)";
    });
  bool has[2] = {false, false};
  for (std::size_t r = 0; r < rows; ++r)
    if (weights.empty() || weights[r] > 0.0f) has[labels[r]] = true;
  require(has[0] || has[1], kTrain, "weights", "are all 0");
  require(has[0] && has[1], kTrain, "labels",
          "must contain both 0 and 1 among the rows of non-zero weight, got only one class");

  Trainer trainer(features, columns, labels, weights, options);
  BoostedTrees model;
  model.columns_ = columns;
  model.base_score_ = trainer.base_score();
  model.roots_.reserve(static_cast<std::size_t>(options.trees));
  for (int t = 0; t < options.trees; ++t) {
    const TrainedTree tree = trainer.grow_tree();
    model.node_begin_.push_back(static_cast<std::int32_t>(model.nodes_.size()));
    model.leaf_begin_.push_back(static_cast<std::int32_t>(model.leaves_.size()));
    model.roots_.push_back(tree.root);
    for (const auto& n : tree.nodes)
      model.nodes_.push_back(Node{n.feature * 2 + (n.nan_left ? 1 : 0), n.threshold, {n.child[0], n.child[1]}});
    model.leaves_.insert(model.leaves_.end(), tree.leaves.begin(), tree.leaves.end());
  }
  model.prepare_walk();
  return model;
}
PARVIS_CATCH_OUT_OF_MEMORY("BoostedTrees::train", "binned features and histograms")

void BoostedTrees::prepare_walk() {
  walk_.clear();
  walk_value_.clear();
  walk_root_.clear();
  walk_steps_.clear();
  walk_.reserve(nodes_.size() + leaves_.size());
  walk_value_.reserve(nodes_.size() + leaves_.size());
  std::vector<std::int32_t> depth;
  int group_steps = 0;
  for (std::size_t t = 0; t < roots_.size(); ++t) {
    const std::int32_t node_end = t + 1 < roots_.size() ? node_begin_[t + 1] : static_cast<std::int32_t>(nodes_.size());
    const std::int32_t leaf_end =
        t + 1 < roots_.size() ? leaf_begin_[t + 1] : static_cast<std::int32_t>(leaves_.size());
    const std::int32_t splits = node_end - node_begin_[t];
    const std::int32_t first = static_cast<std::int32_t>(walk_.size());
    // Splits first, in their order, then the leaves: split k is walk node first + k, leaf j is
    // first + splits + j.
    auto walk_index = [&](std::int32_t child) { return child >= 0 ? first + child : first + splits + ~child; };
    depth.assign(static_cast<std::size_t>(splits), 0);
    int deepest = 0;
    for (std::int32_t k = 0; k < splits; ++k) {
      const Node& n = nodes_[static_cast<std::size_t>(node_begin_[t] + k)];
      walk_.push_back(Node{n.feature_nan, n.threshold, {walk_index(n.child[0]), walk_index(n.child[1])}});
      walk_value_.push_back(0.0);
      // A split names only later splits (from_text and train both make sure), so depths are known
      // in index order.
      for (const std::int32_t c : n.child) {
        const int d = depth[static_cast<std::size_t>(k)] + 1;
        if (c >= 0)
          depth[static_cast<std::size_t>(c)] = d;
        else
          deepest = std::max(deepest, d);
      }
    }
    for (std::int32_t j = leaf_begin_[t]; j < leaf_end; ++j) {
      const std::int32_t self = static_cast<std::int32_t>(walk_.size());
      walk_.push_back(Node{0, 0.0f, {self, self}});
      walk_value_.push_back(leaves_[static_cast<std::size_t>(j)]);
    }
    walk_root_.push_back(walk_index(roots_[t]));
    group_steps = std::max(group_steps, deepest);
    if ((t + 1) % kWalkGroup == 0 || t + 1 == roots_.size()) {
      walk_steps_.push_back(group_steps);
      group_steps = 0;
    }
  }
}

double BoostedTrees::raw_score(const float* row) const {
  require(!empty(), "BoostedTrees::raw_score", "model", "is empty (default-constructed, no trees)");
  require(row != nullptr, "BoostedTrees::raw_score", "row", "is null");
  const Node* walk = walk_.data();
  auto step = [&](std::int32_t n) {
    const Node& node = walk[n];
    const float x = row[node.feature_nan >> 1];
    // NaN fails every comparison, so it goes right unless the split sends it left.
    const int nan_goes_left = static_cast<int>(x != x) & (node.feature_nan & 1);
    const int right = static_cast<int>(!(x <= node.threshold)) & (nan_goes_left ^ 1);
    return node.child[right];
  };
  double sum = base_score_;
  const int trees = static_cast<int>(walk_root_.size());
  for (int first = 0, group = 0; first < trees; first += kWalkGroup, ++group) {
    const int count = std::min(kWalkGroup, trees - first);
    const int steps = walk_steps_[static_cast<std::size_t>(group)];
    std::int32_t at[kWalkGroup];
    for (int k = 0; k < count; ++k) at[k] = walk_root_[static_cast<std::size_t>(first + k)];
    if (count == kWalkGroup) {
      // Unrolled, so that the cursors stay in registers and the 8 walks interleave.
      for (int s = 0; s < steps; ++s) {
#pragma GCC unroll 8
        for (int k = 0; k < kWalkGroup; ++k) at[k] = step(at[k]);
      }
    } else {
      for (int s = 0; s < steps; ++s)
        for (int k = 0; k < count; ++k) at[k] = step(at[k]);
    }
    // Tree order, whatever the grouping: the sum is the same on every build of the model.
    for (int k = 0; k < count; ++k) sum += walk_value_[static_cast<std::size_t>(at[k])];
  }
  return sum;
}

double BoostedTrees::probability(const float* row) const { return 1.0 / (1.0 + std::exp(-raw_score(row))); }

std::vector<double> BoostedTrees::probabilities(const std::vector<float>& features) const try {
  require(!empty(), "BoostedTrees::probabilities", "model", "is empty (default-constructed, no trees)");
  require(features.size() % static_cast<std::size_t>(columns_) == 0, "BoostedTrees::probabilities", "features", [&] {
    return "has " + std::to_string(features.size()) + " values, not a multiple of the model's " +
           std::to_string(columns_) + " columns";
  });
  const std::size_t rows = features.size() / static_cast<std::size_t>(columns_);
  std::vector<double> out(rows);
  // Rows are independent: each result is the one probability() gives, on any number of threads.
  parallel_for_each_chunk(tbb::blocked_range<std::size_t>(0, rows, 512),
                          [&](const tbb::blocked_range<std::size_t>& range) {
                            for (std::size_t r = range.begin(); r < range.end(); ++r)
                              out[r] = probability(features.data() + r * static_cast<std::size_t>(columns_));
                          });
  return out;
}
PARVIS_CATCH_OUT_OF_MEMORY("BoostedTrees::probabilities", "the result")

std::string BoostedTrees::to_text() const {
  std::string out = kHeader;
  out += " ";
  append_number(out, static_cast<long long>(kFormatVersion));
  out += " columns ";
  append_number(out, static_cast<long long>(columns_));
  out += " trees ";
  append_number(out, static_cast<long long>(roots_.size()));
  out += " base ";
  append_number(out, base_score_);
  out += "\n";
  for (std::size_t t = 0; t < roots_.size(); ++t) {
    const std::int32_t node_end = t + 1 < roots_.size() ? node_begin_[t + 1] : static_cast<std::int32_t>(nodes_.size());
    const std::int32_t leaf_end =
        t + 1 < roots_.size() ? leaf_begin_[t + 1] : static_cast<std::int32_t>(leaves_.size());
    out += "tree ";
    append_number(out, static_cast<long long>(t));
    out += " splits ";
    append_number(out, static_cast<long long>(node_end - node_begin_[t]));
    for (std::int32_t i = node_begin_[t]; i < node_end; ++i) {
      const Node& n = nodes_[static_cast<std::size_t>(i)];
      out += " ";
      append_number(out, static_cast<long long>(n.feature_nan >> 1));
      out += " ";
      append_number(out, n.threshold);
      out += (n.feature_nan & 1) ? " L " : " R ";
      append_child(out, n.child[0]);
      out += " ";
      append_child(out, n.child[1]);
    }
    out += " leaves";
    for (std::int32_t i = leaf_begin_[t]; i < leaf_end; ++i) {
      out += " ";
      append_number(out, leaves_[static_cast<std::size_t>(i)]);
    }
    out += "\n";
  }
  return out;
}

BoostedTrees BoostedTrees::from_text(const std::string& text) try {
  // Lines, each with its number for the messages; a last line end is optional, '\r' before '\n' is
  // allowed (a file written on Windows).
  // Only as many lines as the largest model has are kept; past them, anything but blank lines is
  // an error, so that a text of a billion line ends costs no memory.
  std::vector<std::string_view> lines;
  {
    constexpr std::size_t kept = static_cast<std::size_t>(kMaxTrees) + 1;
    std::string_view rest(text);
    std::size_t number = 0;
    while (!rest.empty()) {
      const std::size_t end = rest.find('\n');
      std::string_view line = rest.substr(0, end);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      ++number;
      if (lines.size() < kept)
        lines.push_back(line);
      else if (line.find_first_not_of(" \t") != std::string_view::npos)
        text_error(number, "is after the last tree (a model has at most 10000 trees)");
      if (end == std::string_view::npos) break;
      rest.remove_prefix(end + 1);
    }
  }
  if (lines.empty()) text_error(1, "is missing: the text is empty (expected the header)");
  for (std::size_t l = 0; l < lines.size(); ++l)
    for (const char c : lines[l]) {
      const unsigned char u = static_cast<unsigned char>(c);
      if ((u < 0x20 && c != '\t') || u >= 0x7f) text_error(l + 1, "has a control or non-ASCII character");
    }

  LineReader header(lines[0], 1);
  if (header.token("the header") != kHeader) header.fail(std::string("is not a header: expected '") + kHeader + "'");
  header.integer("the format version", kFormatVersion, kFormatVersion);
  header.keyword("columns");
  const int columns = static_cast<int>(header.integer("columns", 0, kMaxColumns));
  header.keyword("trees");
  const int trees = static_cast<int>(header.integer("trees", columns == 0 ? 0 : 1, columns == 0 ? 0 : kMaxTrees));
  header.keyword("base");
  const double base = header.real<double>("base", true);
  if (!header.at_end()) header.fail("has text after the base score");
  if (columns == 0 && base != 0.0) header.fail("base must be 0 for an empty model");

  // The tree lines, then nothing but empty lines.
  const std::size_t last = lines.size();
  if (last - 1 < static_cast<std::size_t>(trees))
    text_error(last + 1, "is missing: expected tree " + std::to_string(last - 1) + " of " + std::to_string(trees));
  for (std::size_t l = static_cast<std::size_t>(trees) + 1; l < last; ++l)
    if (!LineReader(lines[l], l + 1).at_end()) text_error(l + 1, "is after the last tree");

  BoostedTrees model;
  model.columns_ = columns;
  model.base_score_ = base;
  model.roots_.reserve(static_cast<std::size_t>(trees));
  model.node_begin_.reserve(static_cast<std::size_t>(trees));
  model.leaf_begin_.reserve(static_cast<std::size_t>(trees));
  std::vector<unsigned char> seen_node, seen_leaf;
  for (int t = 0; t < trees; ++t) {
    LineReader line(lines[static_cast<std::size_t>(t) + 1], static_cast<std::size_t>(t) + 2);
    line.keyword("tree");
    line.integer("the tree number", t, t);
    line.keyword("splits");
    const int splits = static_cast<int>(line.integer("splits", 0, kMaxSplits));
    const int leaves = splits + 1;
    model.node_begin_.push_back(static_cast<std::int32_t>(model.nodes_.size()));
    model.leaf_begin_.push_back(static_cast<std::int32_t>(model.leaves_.size()));
    model.roots_.push_back(splits > 0 ? 0 : ~0);
    // A tree: every split and every leaf but the root is named exactly once, and a split names only
    // later splits, so that a walk from split 0 always ends at a leaf.
    seen_node.assign(static_cast<std::size_t>(splits), 0);
    seen_leaf.assign(static_cast<std::size_t>(leaves), 0);
    for (int i = 0; i < splits; ++i) {
      const int feature = static_cast<int>(line.integer("a feature", 0, columns - 1));
      const float threshold = line.real<float>("a threshold", false);
      const std::string_view direction = line.token("the NaN direction");
      if (direction != "L" && direction != "R") line.fail("has a NaN direction that is neither L nor R");
      Node node{feature * 2 + (direction == "L" ? 1 : 0), threshold, {0, 0}};
      for (int side = 0; side < 2; ++side) {
        const std::int32_t c = line.child(splits, leaves);
        if (c >= 0) {
          if (c <= i)
            line.fail("split " + std::to_string(i) + " names split " + std::to_string(c) + ", not a later one");
          if (seen_node[static_cast<std::size_t>(c)]++) line.fail("names split " + std::to_string(c) + " twice");
        } else if (seen_leaf[static_cast<std::size_t>(~c)]++) {
          line.fail("names leaf " + std::to_string(~c) + " twice");
        }
        node.child[side] = c;
      }
      model.nodes_.push_back(node);
    }
    // splits + 1 leaves named once each and splits 1.. named once each: nothing is left unnamed.
    for (int i = 1; i < splits; ++i)
      if (!seen_node[static_cast<std::size_t>(i)]) line.fail("never names split " + std::to_string(i));
    line.keyword("leaves");
    for (int i = 0; i < leaves; ++i) model.leaves_.push_back(line.real<double>("a leaf value", true));
    if (!line.at_end()) line.fail("has more than " + std::to_string(leaves) + " leaf values");
  }
  model.prepare_walk();
  return model;
}
PARVIS_CATCH_OUT_OF_MEMORY("BoostedTrees::from_text", "the model")

}  // namespace parvis
