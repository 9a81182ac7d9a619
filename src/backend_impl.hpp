#pragma once
// What every backend provides to Executor. Kernels reach their backend through
// Executor::impl() and a checked downcast (cpu_backend() / opencl_backend()).

#include <memory>
#include <string>
#include <vector>

#include "parvis/executor.hpp"

namespace parvis::detail {

class BackendImpl {
 public:
  virtual ~BackendImpl() = default;

  virtual Backend backend() const = 0;
  virtual std::string description() const = 0;

  virtual std::shared_ptr<Storage> allocate(std::size_t bytes) = 0;
  virtual std::shared_ptr<Storage> wrap(std::uint8_t* data, std::size_t bytes) = 0;
  virtual void upload(const ConstHostView& source, const Image& destination) = 0;
  virtual void download(const Image& source, const HostView& destination) = 0;
  virtual HostView map(const Image& image, void** token) = 0;
  virtual void unmap(const Image& image, void* token) noexcept = 0;
  virtual void fill(const Image& image, std::uint8_t value) = 0;
  virtual void finish() = 0;
  virtual void set_profiling(bool enabled) = 0;
  virtual bool profiling() const = 0;
  // Waits, then moves the recorded timings into `out` (reusing its storage), clearing the record.
  virtual void take_timings(std::vector<StageTiming>& out) = 0;
  virtual void warm_up() = 0;

  // Why this backend was chosen when "auto" fell back; empty otherwise.
  std::string selection_note;
};

// Throws unless `image` is non-empty storage of `backend` in `format` (argument names the image).
void require_image(const BackendImpl& backend, const Image& image, PixelFormat format, const char* function,
                   const char* argument);
void require_image_on(const BackendImpl& backend, const Image& image, const char* function, const char* argument);
void require_same_size(const Image& a, const Image& b, const char* function, const char* a_name, const char* b_name);

}  // namespace parvis::detail
