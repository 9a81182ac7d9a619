// Separable Gaussian (SPEC section 8) and threshold: one work item per output pixel.
// parvis-variants: -DINPUT_U8=1 | -DINPUT_U8=0
//
// Each pixel's sum starts at 0 and adds w[k] * v in increasing k over the taps inside the image,
// the same order as the CPU body, so the results are identical (FP_CONTRACT is off).

#if INPUT_U8
#define INPUT_TYPE uchar
#else
#define INPUT_TYPE float
#endif

__kernel void gaussian_horizontal(__global const INPUT_TYPE* src, uint src_offset, uint src_stride, __global float* dst,
                                  uint dst_offset, uint dst_stride, int width, int height,
                                  __constant const float* weights, int radius) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  __global const INPUT_TYPE* row = PARVIS_CONST_ROW(INPUT_TYPE, src, src_offset, src_stride, y);
  float sum = 0.0f;
  for (int k = 0; k <= 2 * radius; ++k) {
    const int sx = x + k - radius;
    if (sx >= 0 && sx < width) sum = sum + weights[k] * (float)row[sx];
  }
  PARVIS_ROW(float, dst, dst_offset, dst_stride, y)[x] = sum;
}

__kernel void gaussian_vertical(__global const float* src, uint src_offset, uint src_stride, __global float* dst,
                                uint dst_offset, uint dst_stride, int width, int height,
                                __constant const float* weights, int radius) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  float sum = 0.0f;
  for (int k = 0; k <= 2 * radius; ++k) {
    const int sy = y + k - radius;
    if (sy >= 0 && sy < height) sum = sum + weights[k] * PARVIS_CONST_ROW(float, src, src_offset, src_stride, sy)[x];
  }
  PARVIS_ROW(float, dst, dst_offset, dst_stride, y)[x] = sum;
}

__kernel void threshold(__global const float* src, uint src_offset, uint src_stride, __global uchar* dst,
                        uint dst_offset, uint dst_stride, int width, int height, float value) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const float v = PARVIS_CONST_ROW(float, src, src_offset, src_stride, y)[x];
  PARVIS_ROW(uchar, dst, dst_offset, dst_stride, y)[x] = v >= value ? (uchar)255 : (uchar)0;
}
