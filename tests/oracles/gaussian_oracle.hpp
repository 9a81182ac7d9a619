// Scalar oracle for SPEC section 8 (separable Gaussian).
// Weights: radius = ceil(3*sigma) in double, w_i = exp(-i*i/(2*sigma*sigma)) for
// i = -radius..radius, normalised to sum 1 in double, then stored as float
// (sigma 0 -> {1.0f}, i.e. no filtering). The filter itself runs in double with
// those float weights widened to double, horizontal pass (sigma_x, along a row)
// then vertical (sigma_y); pixels outside the image count as 0 (BORDER_CONSTANT).
// Zero padding makes the two 1-D passes equal to the full 2-D zero-padded sum.
#pragma once
#include <cmath>
#include <stdexcept>
#include <vector>

namespace parvis_oracle {

inline std::vector<float> gaussian_weights(double sigma) {
  if (!std::isfinite(sigma) || sigma < 0.0)
    throw std::invalid_argument("gaussian_weights: sigma must be finite and >= 0");
  if (sigma == 0.0) return {1.0f};
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<double> w;
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    const double v = std::exp(-static_cast<double>(i) * i / (2.0 * sigma * sigma));
    w.push_back(v);
    sum += v;
  }
  std::vector<float> out;
  for (double v : w) out.push_back(static_cast<float>(v / sum));
  return out;
}

inline std::vector<double> gaussian_filter(const std::vector<double>& img, int width, int height, double sigma_x,
                                           double sigma_y) {
  if (width < 0 || height < 0 || img.size() != static_cast<size_t>(width) * static_cast<size_t>(height))
    throw std::invalid_argument("gaussian_filter: image size does not match width*height");
  const std::vector<float> wx = gaussian_weights(sigma_x);
  const std::vector<float> wy = gaussian_weights(sigma_y);
  const int rx = static_cast<int>(wx.size() / 2);
  const int ry = static_cast<int>(wy.size() / 2);
  auto at = [&](const std::vector<double>& a, int x, int y) { return a[static_cast<size_t>(y) * width + x]; };

  std::vector<double> tmp(img.size(), 0.0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double s = 0.0;
      for (int k = -rx; k <= rx; ++k) {
        const int sx = x + k;
        if (sx < 0 || sx >= width) continue;
        s += static_cast<double>(wx[k + rx]) * at(img, sx, y);
      }
      tmp[static_cast<size_t>(y) * width + x] = s;
    }

  std::vector<double> out(img.size(), 0.0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double s = 0.0;
      for (int k = -ry; k <= ry; ++k) {
        const int sy = y + k;
        if (sy < 0 || sy >= height) continue;
        s += static_cast<double>(wy[k + ry]) * at(tmp, x, sy);
      }
      out[static_cast<size_t>(y) * width + x] = s;
    }
  return out;
}

}  // namespace parvis_oracle
