#pragma once
// The life of tracks, the same for balls and obstacles: gated pairs assigned cheapest first,
// confirmation after enough hits, tentative tracks dropped soon and confirmed ones after a time
// unseen, a full table giving the weakest tentative slot to a new track, and the confidence.
// `Track` is a tracker's slot type with a public `out` (id, confirmed, hits, frames, first_seen_s,
// last_seen_s, confidence) and `misses`. Nothing here allocates: the vectors are reserved by the
// trackers' constructors.

#include <algorithm>
#include <vector>

#include "parvis/tracking.hpp"  // GatedPair, TrackRules

namespace parvis::detail {

// Every track has one more frame and, until a measurement is assigned to it, one more miss.
template <typename Track>
void begin_frame(std::vector<Track>& tracks) {
  for (Track& t : tracks) {
    t.out.frames += 1;
    t.misses += 1;
  }
}

// Assigns the gated pairs cheapest first, each track and each measurement at most once, and calls
// correct(track, measurement index) for each assignment. `used` is sized to the measurements.
template <typename Track, typename Correct>
void assign_cheapest_first(std::vector<Track>& tracks, std::vector<GatedPair>& pairs, std::vector<char>& used,
                           std::size_t measurements, double time_s, const TrackRules& rules, Correct&& correct) {
  std::sort(pairs.begin(), pairs.end(), [](const GatedPair& a, const GatedPair& b) { return a.cost < b.cost; });
  used.assign(measurements, 0);
  for (const GatedPair& p : pairs) {
    Track& t = tracks[static_cast<std::size_t>(p.track)];
    const std::size_t m = static_cast<std::size_t>(p.measurement);
    if (used[m] || t.misses == 0) continue;  // misses == 0: this track already has one this frame
    used[m] = 1;
    correct(t, m);
    t.misses = 0;
    t.out.hits += 1;
    t.out.last_seen_s = time_s;
    if (t.out.hits >= rules.confirm_hits) t.out.confirmed = true;
  }
}

// Drops what is no longer seen: tentative tracks after tentative_misses frames in a row without a
// measurement, confirmed ones after max_unseen_s.
template <typename Track>
void drop_lost(std::vector<Track>& tracks, double time_s, const TrackRules& rules) {
  for (std::size_t i = tracks.size(); i-- > 0;) {
    const Track& t = tracks[i];
    const bool lost =
        t.out.confirmed ? time_s - t.out.last_seen_s > rules.max_unseen_s : t.misses > rules.tentative_misses;
    if (lost) {
      tracks[i] = tracks.back();
      tracks.pop_back();
    }
  }
}

// Room for one more track: true when there is a free slot or a tentative track gave up its slot
// (the one with the fewest hits); false when every slot holds a confirmed track.
template <typename Track>
bool make_room(std::vector<Track>& tracks, int max_tracks) {
  if (static_cast<int>(tracks.size()) < max_tracks) return true;
  auto weakest = tracks.end();
  for (auto it = tracks.begin(); it != tracks.end(); ++it)
    if (!it->out.confirmed && (weakest == tracks.end() || it->out.hits < weakest->out.hits)) weakest = it;
  if (weakest == tracks.end()) return false;
  *weakest = tracks.back();
  tracks.pop_back();
  return true;
}

// A new track's published record: one hit, seen now, confirmed at once when one hit is enough.
template <typename Out>
void start_record(Out& out, int id, double time_s, const TrackRules& rules) {
  out.id = id;
  out.hits = 1;
  out.frames = 1;
  out.first_seen_s = out.last_seen_s = time_s;
  out.confirmed = rules.confirm_hits <= 1;
}

// Oldest first, so that indices follow the tracks' age whatever the drops did; and the confidence:
// the share of frames with a measurement times the recency 1 - unseen / max_unseen_s.
template <typename Track>
void order_and_rate(std::vector<Track>& tracks, double time_s, const TrackRules& rules) {
  std::sort(tracks.begin(), tracks.end(), [](const Track& a, const Track& b) { return a.out.id < b.out.id; });
  for (Track& t : tracks) {
    const double seen_share = static_cast<double>(t.out.hits) / std::max(1, t.out.frames);
    const double recency =
        rules.max_unseen_s > 0 ? std::max(0.0, 1.0 - (time_s - t.out.last_seen_s) / rules.max_unseen_s) : 1.0;
    t.out.confidence = seen_share * recency;
  }
}

}  // namespace parvis::detail
