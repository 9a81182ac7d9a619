#pragma once
// The CPU backend: a oneTBB task arena for the data-parallel loops and one submission thread per
// executor that runs launches in order, so that submitting never blocks the caller.
//
// Latency matters as much as throughput: a pipeline launches many kernels of tens of microseconds.
// So the submission thread and finish() spin briefly before they sleep (back-to-back launches never
// pay a futex wake-up), and loops whose work is small run as one chunk on the submission thread
// instead of waking the arena's workers.

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "parvis/error.hpp"
#include "runtime/backend.hpp"
#include "runtime/cpu/inline_task.hpp"
#include "runtime/cpu/tsan_annotations.hpp"

namespace parvis::detail {

// A StageTimer's record on the CPU backend: the submission thread appends each timed task's time
// as it finishes; take() waits until every launch timed since the last clear() has reported.
class CpuTimingSink final : public TimingSink {
 public:
  CpuTimingSink() { records_.reserve(256); }
  // At submission: counts one more launch to wait for; returns the record's generation.
  std::uint64_t expect_one() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++expected_;
    return generation_;
  }
  // After the task ran: a launch of an older generation (submitted before a clear()) is dropped.
  void record(std::uint64_t generation, const char* stage, double milliseconds) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (generation != generation_) return;
      records_.push_back({stage, milliseconds});
    }
    reported_.notify_all();
  }
  void clear() override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++generation_;
    expected_ = 0;
    records_.clear();
  }
  void take(std::vector<StageTiming>& out) override;

 private:
  struct Record {
    const char* stage;
    double milliseconds;
  };
  std::mutex mutex_;
  std::condition_variable reported_;
  std::uint64_t generation_ = 0;
  std::size_t expected_ = 0;
  std::vector<Record> records_;  // capacity kept across frames
};

// What a queued task uses beyond its views and scalars: the memory of its Images and the state of
// its plan. The slot holds them until the task has run, so a caller may destroy its plan, its
// Images or its last Executor handle right after a launch. The one way tasks keep anything alive:
// closures capture views, never Images.
class Hold {
 public:
  template <typename... Things>
  explicit Hold(const Things&... things) {
    (add(things), ...);
  }
  Hold() = default;

 private:
  void add(const Image& image) {
    if (image.storage()) push(image.storage());
  }
  template <typename T>
  void add(const std::shared_ptr<T>& state) {
    push(state);
  }
  template <typename Container, typename = decltype(std::declval<Container>().begin())>
  void add(const Container& images) {
    for (const Image& image : images) add(image);
  }
  void push(std::shared_ptr<const void> thing) {
    if (count_ == capacity) throw_error("internal: a launch holds more than " + std::to_string(capacity) + " things");
    items_[count_++] = std::move(thing);
  }
  static constexpr int capacity = 16;
  std::array<std::shared_ptr<const void>, capacity> items_;
  int count_ = 0;
};

class CpuBackend final : public BackendImpl {
 public:
  explicit CpuBackend(int threads);
  ~CpuBackend() override;

  Backend backend() const override { return Backend::cpu; }
  std::string description() const override;
  std::shared_ptr<Storage> allocate(std::size_t bytes) override;
  std::shared_ptr<Storage> wrap(std::uint8_t* data, std::size_t bytes) override;
  void upload(const ConstHostView& source, const Image& destination) override;
  void download(const Image& source, const HostView& destination) override;
  HostView map(const Image& image, void** token) override;
  void unmap(const Image&, void*) noexcept override {}
  void fill(const Image& image, std::uint8_t value) override;
  void finish() override;
  std::shared_ptr<TimingSink> make_timing_sink() override { return std::make_shared<CpuTimingSink>(); }
  void warm_up() override {}

  int threads() const { return threads_; }
  // The most threads an executor may ask for (the spec string "cpu:<n>" has the same limit).
  static constexpr int max_threads = 1024;

  // The index of the calling thread among this executor's pool threads, for per-thread scratch.
  // Loops that run inline (one thread, small work) run on the submission thread outside the arena,
  // alone, so they take slot 0.
  static int thread_slot() {
    const int index = tbb::this_task_arena::current_thread_index();
    return index < 0 ? 0 : index;
  }

  // Queues `task` behind earlier submissions, holding `hold` until it has run. A task that throws
  // is reported by finish().
  template <typename F>
  void submit(const char* stage, Hold hold, F&& task) {
    // The calling thread's running StageTimer, if it times this executor.
    std::shared_ptr<CpuTimingSink> sink = std::static_pointer_cast<CpuTimingSink>(active_sink(*this));
    std::unique_lock<std::mutex> lock(mutex_);
    // A full ring means the caller is far ahead of the work: wait for a slot (back-pressure).
    if (tail_ - head_ == ring_size) {
      ++space_waiters_;
      wake_submitters_.wait(lock, [this] { return tail_ - head_ < ring_size; });
      --space_waiters_;
    }
    Slot& slot = ring_->slots[tail_ % ring_size];
    slot.task.emplace(std::forward<F>(task));
    slot.hold = std::move(hold);
    slot.stage = stage;
    // Counted once the launch is surely queued, so that take() never waits for one that is not.
    slot.generation = sink ? sink->expect_one() : 0;
    slot.sink = std::move(sink);
    ++tail_;
    submitted_.fetch_add(1, std::memory_order_release);
    const bool wake = worker_sleeping_;
    lock.unlock();
    // A spinning worker sees the count change; only a sleeping one needs the (costly) notification.
    if (wake) wake_worker_.notify_one();
  }

  // Below this many units of work (a launcher passes pixels, or points) a loop runs as one chunk on
  // the calling thread: waking the workers and joining them costs more than the split saves.
  static constexpr std::size_t inline_work = std::size_t{1} << 16;
  static constexpr std::size_t unknown_work = static_cast<std::size_t>(-1);

  // Chunks per thread of a parallel_rows loop. One chunk per thread was measured to leave all of a
  // loop to the first thread when the second joined late (93-99 % of a registration map pass under
  // load): with four, a late thread still takes the chunks left when it arrives.
  static constexpr int row_chunks_per_thread = 4;

  // Splits [0, rows) into row_chunks_per_thread equal chunks per thread, run on the arena, each as
  // body(first_row, end_row); a thread takes the next chunk when it is free. `work` (e.g.
  // rows * width) lets small loops run inline, as body(0, rows). Call it from a task.
  template <typename Body>
  void parallel_rows(int rows, const Body& body, std::size_t work = unknown_work) const {
    if (rows <= 0) return;
    if (runs_inline(rows, work)) {
      body(0, rows);
      return;
    }
    // Set before the fork is released: the workers read it, and TSan sees oneTBB's hand-over only
    // through the annotations.
    const int chunks = std::min(rows, threads_ * row_chunks_per_thread);
    char fork = 0, join = 0;
    PARVIS_TSAN_RELEASE(&fork);
    arena_->execute([&] {
      tbb::parallel_for(0, chunks, [&](int chunk) {
        PARVIS_TSAN_ACQUIRE(&fork);
        body(static_cast<int>(static_cast<long long>(rows) * chunk / chunks),
             static_cast<int>(static_cast<long long>(rows) * (chunk + 1) / chunks));
        PARVIS_TSAN_RELEASE(&join);
      });
    });
    PARVIS_TSAN_ACQUIRE(&join);
  }

  // Runs body(chunk, first, end) over `chunks` fixed, equal chunks of [0, count): chunk indices
  // are stable, so per-chunk partial results can be merged in a fixed order. Small work runs the
  // same chunks one after the other on the calling thread.
  template <typename Body>
  void parallel_chunks(int count, int chunks, const Body& body, std::size_t work = unknown_work) const {
    const auto run_chunk = [&](int chunk) {
      const long long first = static_cast<long long>(count) * chunk / chunks;
      const long long end = static_cast<long long>(count) * (chunk + 1) / chunks;
      body(chunk, static_cast<int>(first), static_cast<int>(end));
    };
    if (runs_inline(chunks, work)) {
      for (int chunk = 0; chunk < chunks; ++chunk) run_chunk(chunk);
      return;
    }
    char fork = 0, join = 0;
    PARVIS_TSAN_RELEASE(&fork);
    arena_->execute([&] {
      tbb::parallel_for(0, chunks, [&](int chunk) {
        PARVIS_TSAN_ACQUIRE(&fork);
        run_chunk(chunk);
        PARVIS_TSAN_RELEASE(&join);
      });
    });
    PARVIS_TSAN_ACQUIRE(&join);
  }

 private:
  struct Slot {
    const char* stage = nullptr;
    std::shared_ptr<CpuTimingSink> sink;  // the timer it was queued under, if any
    std::uint64_t generation = 0;
    InlineTask task;
    Hold hold;
  };
  static constexpr std::uint64_t ring_size = 64;
  struct Ring {
    Slot slots[ring_size];
  };
  bool runs_inline(int parts, std::size_t work) const { return threads_ == 1 || parts < 2 || work < inline_work; }
  void worker_loop();

  int threads_;
  std::shared_ptr<tbb::task_arena> arena_;
  std::mutex mutex_;
  std::condition_variable wake_worker_;
  std::condition_variable wake_waiters_;
  std::condition_variable wake_submitters_;
  std::shared_ptr<Ring> ring_;         // shared with worker_loop, which may outlive the object (see the destructor)
  std::uint64_t head_ = 0, tail_ = 0;  // slots [head_, tail_) are queued; the worker runs ring_[head_]
  int space_waiters_ = 0;
  // Tasks queued and tasks done since construction, readable without the mutex so that the worker
  // and finish() can spin on them; written under the mutex so that sleepers never miss a change.
  std::atomic<std::uint64_t> submitted_{0};
  std::atomic<std::uint64_t> completed_{0};
  std::atomic<bool> stopping_{false};
  bool worker_sleeping_ = false;
  int waiters_ = 0;
  std::exception_ptr failure_;
  std::thread worker_;
};

CpuBackend& cpu_backend(const Executor& executor);
// The work hint of a per-pixel loop over `view`.
inline std::size_t pixels(const ConstHostView& view) {
  return static_cast<std::size_t>(view.width) * static_cast<std::size_t>(view.height);
}
// Host pointer to pixel (0, 0) of an image on the CPU backend, as a view.
HostView cpu_view(const Image& image);

}  // namespace parvis::detail
