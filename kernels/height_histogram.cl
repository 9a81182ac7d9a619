// Ground-plane height histograms (SPEC section 6).
// parvis-variants: -cl-fp32-correctly-rounded-divide-sqrt | -DLOCAL_BINS=1 -cl-fp32-correctly-rounded-divide-sqrt
//
// The launcher adds -cl-fp32-correctly-rounded-divide-sqrt wherever the device supports it: the row
// and column are floor((x_max - x) / cell), and OpenCL's default division may be 2.5 ulp off, which
// would move points that lie on a cell edge. With it, every operation rounds like the CPU body's.
//
// Counts are integers, so atomic increments in any order give the same planes. LOCAL_BINS=1 keeps a
// work-group's histogram in local memory and adds it to the global counts once (used when all bins
// fit); otherwise every point increments the global counts directly.

// The bin index band * rows * cols + row * cols + col of a camera-frame point, or -1.
inline int height_bin(float X, float Y, float Z, const float16 pose, float cell, float x_max, float y_max, int rows,
                      int cols, int bands, __constant const float* edges) {
  if (!(isfinite(X) && isfinite(Y) && isfinite(Z))) return -1;
  const float x = ((pose.s0 * X + pose.s1 * Y) + pose.s2 * Z) + pose.s9;
  const float y = ((pose.s3 * X + pose.s4 * Y) + pose.s5 * Z) + pose.sa;
  const float z = ((pose.s6 * X + pose.s7 * Y) + pose.s8 * Z) + pose.sb;
  const float row = floor((x_max - x) / cell);
  const float col = floor((y_max - y) / cell);
  if (!(row >= 0.0f && row < (float)rows && col >= 0.0f && col < (float)cols)) return -1;
  int above = 0;
  for (int k = 0; k <= bands; ++k) above += z >= edges[k] ? 1 : 0;
  if (above == 0 || above > bands) return -1;
  return ((above - 1) * rows + (int)row) * cols + (int)col;
}

#if LOCAL_BINS
// A fixed number of work-groups, each striding over the whole cloud.
__kernel void height_hist(__global const float* cloud, uint cloud_offset, uint cloud_stride, int width, int height,
                          float16 pose, float cell, float x_max, float y_max, int rows, int cols, int bands,
                          __constant const float* edges, __global uint* counts, __local uint* local_bins) {
  const int bins = bands * rows * cols;
  for (int i = get_local_id(0); i < bins; i += get_local_size(0)) local_bins[i] = 0;
  barrier(CLK_LOCAL_MEM_FENCE);
  const int points = width * height;
  for (int i = get_global_id(0); i < points; i += get_global_size(0)) {
    const int py = i / width;
    const int px = i - py * width;
    __global const float* p = PARVIS_CONST_ROW(float, cloud, cloud_offset, cloud_stride, py) + 3 * px;
    const int bin = height_bin(p[0], p[1], p[2], pose, cell, x_max, y_max, rows, cols, bands, edges);
    if (bin >= 0) atomic_inc(&local_bins[bin]);
  }
  barrier(CLK_LOCAL_MEM_FENCE);
  for (int i = get_local_id(0); i < bins; i += get_local_size(0)) {
    const uint n = local_bins[i];
    if (n != 0) atomic_add(&counts[i], n);
  }
}
#else
__kernel void height_hist(__global const float* cloud, uint cloud_offset, uint cloud_stride, int width, int height,
                          float16 pose, float cell, float x_max, float y_max, int rows, int cols, int bands,
                          __constant const float* edges, __global uint* counts) {
  const int px = get_global_id(0);
  const int py = get_global_id(1);
  if (px >= width || py >= height) return;
  __global const float* p = PARVIS_CONST_ROW(float, cloud, cloud_offset, cloud_stride, py) + 3 * px;
  const int bin = height_bin(p[0], p[1], p[2], pose, cell, x_max, y_max, rows, cols, bands, edges);
  if (bin >= 0) atomic_inc(&counts[bin]);
}
#endif

// Copies one band's plane of the packed counts into a caller's image (any offset and stride).
__kernel void copy_band(__global const uint* counts, int first_row, __global uint* dst, uint dst_offset,
                        uint dst_stride, int cols, int rows) {
  const int c = get_global_id(0);
  const int r = get_global_id(1);
  if (c >= cols || r >= rows) return;
  PARVIS_ROW(uint, dst, dst_offset, dst_stride, r)[c] = counts[(first_row + r) * cols + c];
}
