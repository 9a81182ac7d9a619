#pragma once
// An image that lives on an executor: host memory on the CPU backend, a cl_mem on OpenCL. Copying
// an Image shares the memory (like cv::Mat); roi() gives a window onto the same memory.

#include <cstddef>
#include <memory>

#include "parvis/pixel_format.hpp"

namespace parvis {

namespace detail {
class BackendImpl;

// Memory owned by one backend. The CPU backend fills `host`; the OpenCL backend derives from it.
class Storage {
 public:
  Storage(const BackendImpl* owner, std::size_t bytes, std::uint8_t* host)
      : owner_(owner), bytes_(bytes), host_(host) {}
  virtual ~Storage() = default;
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;

  const BackendImpl* owner() const { return owner_; }
  std::size_t bytes() const { return bytes_; }
  std::uint8_t* host() const { return host_; }

 private:
  const BackendImpl* owner_;
  std::size_t bytes_;
  std::uint8_t* host_;
};
}  // namespace detail

class Image {
 public:
  Image() = default;
  Image(std::shared_ptr<detail::Storage> storage, std::size_t offset, int width, int height, std::size_t stride,
        PixelFormat format);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t stride() const { return stride_; }  // bytes between rows
  std::size_t offset() const { return offset_; }  // bytes from the storage's start to pixel (0, 0)
  PixelFormat format() const { return format_; }
  bool empty() const { return width_ == 0 || height_ == 0; }
  std::size_t row_bytes() const { return static_cast<std::size_t>(width_) * bytes_per_pixel(format_); }

  // A window of this image; coordinates of kernels run on it are relative to its top-left pixel.
  Image roi(int x, int y, int width, int height) const;

  const std::shared_ptr<detail::Storage>& storage() const { return storage_; }

 private:
  std::shared_ptr<detail::Storage> storage_;
  std::size_t offset_ = 0;
  int width_ = 0;
  int height_ = 0;
  std::size_t stride_ = 0;
  PixelFormat format_ = PixelFormat::u8;
};

}  // namespace parvis
