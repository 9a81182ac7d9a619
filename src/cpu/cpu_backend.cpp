#include "cpu/cpu_backend.hpp"

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>

#include "parvis/error.hpp"

namespace parvis::detail {
namespace {

// One arena per thread count, shared by every executor that asks for it; oneTBB's global worker
// pool is shared by all arenas, so several executors never run more threads than the hardware has.
//
// Except under ThreadSanitizer, where each executor gets its own. When the slots of a shared arena
// are taken, execute() hands one executor's loop to another executor's thread inside oneTBB's
// library, which is not instrumented, and that thread reads the loop's functor on the first
// thread's stack before any annotation of ours can run. TSan reported exactly that read as a race
// (Concurrency.ThreadsWithTheirOwnExecutors*, once in many CI runs). With one arena per executor
// only its own submission thread ever enters, so nothing is handed over that way, and the data
// races TSan looks for, inside a kernel and between threads sharing one executor, are unchanged.
std::shared_ptr<tbb::task_arena> shared_arena(int threads) {
#ifdef PARVIS_TSAN
  return std::make_shared<tbb::task_arena>(threads);
#else
  static std::mutex mutex;
  static std::map<int, std::weak_ptr<tbb::task_arena>> arenas;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = arenas[threads];
  auto arena = slot.lock();
  if (!arena) {
    arena = std::make_shared<tbb::task_arena>(threads);
    slot = arena;
  }
  return arena;
#endif
}

// How long the submission thread waits for the next launch, and finish() for the last one, before
// they sleep. Short on purpose: a pipeline's launches follow each other within microseconds, and
// the smallest tasks finish within a few, but a longer spin competes for the core with the thread
// doing the work (measured: a 100 us finish() spin made gaussian/cpu/160x160 slower on 2 cores).
constexpr std::chrono::microseconds worker_spin{20};
constexpr std::chrono::microseconds finish_spin{10};

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

// Spins until done() or until `limit` has passed; true when done() held. Reads the clock only every
// few dozen checks, and yields the core now and then so that a spinning thread does not hold off a
// worker that has the real work (this machine may have fewer cores than threads).
template <typename Done>
bool spin_until(const Done& done, std::chrono::microseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (unsigned i = 1;; ++i) {
    if (done()) return true;
    if (i % 64 == 0) {
      if (std::chrono::steady_clock::now() >= deadline) return done();
      std::this_thread::yield();
    } else {
      cpu_relax();
    }
  }
}

class HostStorage final : public Storage {
 public:
  HostStorage(const BackendImpl* owner, std::size_t bytes, std::uint8_t* data, bool owned)
      : Storage(owner, bytes, data), owned_(owned) {}
  ~HostStorage() override {
    if (owned_) std::free(host());
  }

 private:
  bool owned_;
};

void copy_rows(const ConstHostView& from, const HostView& to) {
  const std::size_t bytes = from.row_bytes();
  for (int y = 0; y < from.height; ++y) std::memcpy(to.row(y), from.row(y), bytes);
}

}  // namespace

CpuBackend::CpuBackend(int threads) {
  const int hardware = tbb::this_task_arena::max_concurrency();
  if (threads < 0) throw_error("Executor::cpu: threads must be >= 0 (0 = all), got " + std::to_string(threads));
  threads_ = threads == 0 ? hardware : threads;
  arena_ = shared_arena(threads_);
  ring_ = std::make_unique<Slot[]>(ring_size);
  timings_.reserve(256);
  worker_ = std::thread([this] { worker_loop(); });
}

CpuBackend::~CpuBackend() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_.store(true);
  }
  wake_worker_.notify_all();
  worker_.join();
}

std::string CpuBackend::description() const {
  return "cpu (oneTBB, " + std::to_string(threads_) + " threads)";
}

std::shared_ptr<Storage> CpuBackend::allocate(std::size_t bytes) {
  // 64-byte alignment keeps rows cache-line aligned and lets SIMD loads stay aligned.
  const std::size_t rounded = (bytes + 63) / 64 * 64;
  void* data = std::aligned_alloc(64, rounded == 0 ? 64 : rounded);
  if (!data) throw_error("Executor::allocate: out of host memory for " + std::to_string(bytes) + " bytes");
  return std::make_shared<HostStorage>(this, bytes, static_cast<std::uint8_t*>(data), true);
}

std::shared_ptr<Storage> CpuBackend::wrap(std::uint8_t* data, std::size_t bytes) {
  return std::make_shared<HostStorage>(this, bytes, data, false);
}

void CpuBackend::upload(const ConstHostView& source, const Image& destination) {
  // Earlier kernels may still read the destination; copying after them keeps submission order.
  finish();
  copy_rows(source, cpu_view(destination));
}

void CpuBackend::download(const Image& source, const HostView& destination) {
  finish();
  const HostView from = cpu_view(source);
  if (from.data == destination.data && from.stride == destination.stride) return;
  copy_rows(as_const(from), destination);
}

HostView CpuBackend::map(const Image& image, void** token) {
  finish();
  *token = nullptr;
  return cpu_view(image);
}

void CpuBackend::fill(const Image& image, std::uint8_t value) {
  const HostView view = cpu_view(image);
  submit("fill", [view, value, keep = image] {
    for (int y = 0; y < view.height; ++y) std::memset(view.row(y), value, view.row_bytes());
  });
}

void CpuBackend::worker_loop() {
  std::uint64_t taken = 0;  // tasks this thread has popped; only it pops
  const auto work_or_stop = [&] {
    return submitted_.load(std::memory_order_acquire) != taken || stopping_.load(std::memory_order_acquire);
  };
  for (;;) {
    spin_until(work_or_stop, worker_spin);
    std::unique_lock<std::mutex> lock(mutex_);
    if (head_ == tail_ && !stopping_.load()) {
      worker_sleeping_ = true;
      wake_worker_.wait(lock, [this] { return stopping_.load() || head_ != tail_; });
      worker_sleeping_ = false;
    }
    if (head_ == tail_) return;  // stopping, and nothing left to run
    // The slot stays ours until head_ moves on, so it runs in place, outside the lock.
    Slot& slot = ring_[head_ % ring_size];
    ++taken;
    lock.unlock();
    const auto start = std::chrono::steady_clock::now();
    std::exception_ptr failure;
    try {
      slot.task.run();
    } catch (...) {
      failure = std::current_exception();
    }
    const auto end = std::chrono::steady_clock::now();
    slot.task.reset();  // the closure's captures (images) are released before the task counts as done
    lock.lock();
    if (failure && !failure_) failure_ = failure;
    if (slot.timed) timings_.push_back({slot.stage, std::chrono::duration<double, std::milli>(end - start).count()});
    ++head_;
    completed_.fetch_add(1, std::memory_order_release);
    if (waiters_ > 0) wake_waiters_.notify_all();
    if (space_waiters_ > 0) wake_submitters_.notify_all();
  }
}

void CpuBackend::finish() {
  // Everything queued before this call; launches that other threads queue meanwhile are not waited for.
  const std::uint64_t target = submitted_.load(std::memory_order_acquire);
  const auto done = [&] { return completed_.load(std::memory_order_acquire) >= target; };
  std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
  if (spin_until(done, finish_spin)) {
    lock.lock();
  } else {
    lock.lock();
    ++waiters_;
    wake_waiters_.wait(lock, done);
    --waiters_;
  }
  if (failure_) {
    std::exception_ptr failure = failure_;
    failure_ = nullptr;
    std::rethrow_exception(failure);
  }
}

void CpuBackend::set_profiling(bool enabled) {
  std::lock_guard<std::mutex> lock(mutex_);
  profiling_ = enabled;
}

void CpuBackend::take_timings(std::vector<StageTiming>& out) {
  finish();
  std::lock_guard<std::mutex> lock(mutex_);
  out.resize(timings_.size());
  for (std::size_t i = 0; i < timings_.size(); ++i) {
    out[i].stage.assign(timings_[i].stage);  // reuses the string's capacity from earlier frames
    out[i].milliseconds = timings_[i].milliseconds;
  }
  timings_.clear();
}

CpuBackend& cpu_backend(const Executor& executor) {
  auto* cpu = dynamic_cast<CpuBackend*>(&executor.impl());
  if (!cpu) throw_error("internal: executor is not a CPU executor");
  return *cpu;
}

HostView cpu_view(const Image& image) {
  return HostView{image.storage()->host() + image.offset(), image.width(), image.height(), image.stride(),
                  image.format()};
}

}  // namespace parvis::detail
