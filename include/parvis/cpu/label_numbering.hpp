#pragma once
// CPU body of the dense numbering of canonical labels (SPEC 4 and 5): the components of a canonical
// label image numbered 0..N-1 in increasing label order, without sorting. A pixel whose label is
// 1 + its own column-major index is its component's first pixel (its "root"); roots taken in
// column-major order are in label order, so a prefix count of roots per column numbers them.
// Used by compact labelling and by region statistics.

#include <cstdint>
#include <vector>

#include "parvis/host_view.hpp"

namespace parvis::cpu {

// Two numberings of the same roots: the dense id (column-major order of the roots, the output
// order) and the raster slot (row-major order of the roots). Accumulators are indexed by slot, and
// the slot of a label is found at its root's row-major position: a row-major pass over the
// labels then touches memory close to the rows it reads, where dense ids would scatter it.
struct LabelNumbering {
  struct Root {
    std::int32_t x, y, label;
  };
  int width = 0, height = 0, chunks = 0;
  std::vector<std::int32_t> column_roots;      // chunks * width: roots per (row chunk, column)
  std::vector<std::vector<Root>> chunk_roots;  // roots of each row chunk in row-major order
  std::vector<std::int32_t> chunk_first_slot;  // chunks
  std::vector<std::int32_t> slot_at;           // width * height: slot of the root at (x, y), row-major
  std::vector<std::int32_t> label_of_slot, id_of_slot, slot_of_id;
  std::int32_t count = 0;  // N

  void resize(int w, int h, int chunk_count) {
    width = w;
    height = h;
    chunks = chunk_count;
    column_roots.assign(static_cast<std::size_t>(chunks) * static_cast<std::size_t>(w), 0);
    chunk_roots.resize(static_cast<std::size_t>(chunks));
    chunk_first_slot.resize(static_cast<std::size_t>(chunks));
    slot_at.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  }

  // Slot of a label, or -1 when the label is not the canonical label of a root of this image.
  std::int32_t slot(std::int32_t label) const {
    if (label < 1 || static_cast<long long>(label) > static_cast<long long>(width) * height) return -1;
    const std::int32_t index = label - 1;  // column-major index of the root
    const std::int32_t x = index / height;
    const std::int32_t y = index - x * height;
    const std::int32_t s = slot_at[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + x];
    return static_cast<std::uint32_t>(s) < static_cast<std::uint32_t>(count) &&
                   label_of_slot[static_cast<std::size_t>(s)] == label
               ? s
               : -1;
  }
};

// Step 1, rows [y0, y1) of chunk `chunk`: finds the roots and counts them per column.
inline void number_find_roots(const ConstHostView& labels, LabelNumbering& n, int chunk, int y0, int y1) {
  std::int32_t* counts = n.column_roots.data() + static_cast<std::size_t>(chunk) * static_cast<std::size_t>(n.width);
  auto& roots = n.chunk_roots[static_cast<std::size_t>(chunk)];
  roots.clear();
  for (int x = 0; x < n.width; ++x) counts[x] = 0;
  const std::int32_t h = n.height;
  for (int y = y0; y < y1; ++y) {
    const std::int32_t* row = labels.row_as<const std::int32_t>(y);
    std::int32_t own = 1 + y;  // the canonical label a root at (x, y) carries
    for (int x = 0; x < n.width; ++x, own += h) {
      if (row[x] == own) {
        ++counts[x];
        roots.push_back({x, y, own});
      }
    }
  }
}

// Step 2, one thread: turns the counts into the first id of each (chunk, column), column-major,
// and the chunk root lists into the first slot of each chunk.
inline void number_prefix(LabelNumbering& n) {
  std::int32_t next = 0;
  for (int x = 0; x < n.width; ++x)
    for (int c = 0; c < n.chunks; ++c) {
      std::int32_t& slot = n.column_roots[static_cast<std::size_t>(c) * static_cast<std::size_t>(n.width) + x];
      const std::int32_t k = slot;
      slot = next;
      next += k;
    }
  n.count = next;
  std::int32_t first = 0;
  for (int c = 0; c < n.chunks; ++c) {
    n.chunk_first_slot[static_cast<std::size_t>(c)] = first;
    first += static_cast<std::int32_t>(n.chunk_roots[static_cast<std::size_t>(c)].size());
  }
  const auto size = static_cast<std::size_t>(next);
  if (n.label_of_slot.size() < size) {
    n.label_of_slot.resize(size);
    n.id_of_slot.resize(size);
    n.slot_of_id.resize(size);
  }
}

// Step 3, per chunk: gives every root of the chunk its id (a chunk meets a column's roots top
// down) and its slot.
inline void number_assign(LabelNumbering& n, int chunk) {
  std::int32_t* first = n.column_roots.data() + static_cast<std::size_t>(chunk) * static_cast<std::size_t>(n.width);
  std::int32_t slot = n.chunk_first_slot[static_cast<std::size_t>(chunk)];
  for (const auto& root : n.chunk_roots[static_cast<std::size_t>(chunk)]) {
    const std::int32_t id = first[root.x]++;
    n.slot_at[static_cast<std::size_t>(root.y) * static_cast<std::size_t>(n.width) + root.x] = slot;
    n.label_of_slot[static_cast<std::size_t>(slot)] = root.label;
    n.id_of_slot[static_cast<std::size_t>(slot)] = id;
    n.slot_of_id[static_cast<std::size_t>(id)] = slot;
    ++slot;
  }
}

// Compaction of rows [y0, y1): canonical label -> 1 + dense id (labels made by the CCL, all valid).
inline void number_compact_rows(const HostView& labels, const LabelNumbering& n, int y0, int y1) {
  for (int y = y0; y < y1; ++y) {
    std::int32_t* row = labels.row_as<std::int32_t>(y);
    std::int32_t previous = 0, replacement = 0;  // runs of one label share the look-up
    for (int x = 0; x < n.width; ++x) {
      const std::int32_t label = row[x];
      if (label == 0) continue;
      if (label != previous) {
        previous = label;
        replacement = 1 + n.id_of_slot[static_cast<std::size_t>(n.slot(label))];
      }
      row[x] = replacement;
    }
  }
}

}  // namespace parvis::cpu
