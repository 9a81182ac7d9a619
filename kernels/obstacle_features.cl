// Obstacle cell features (parvis/obstacle_features.hpp), one work item per cell.
// parvis-variants: -DBANDS=3
//
// BANDS is the number of count planes; they arrive as one buffer each (up to 8).

__kernel void obstacle_features(__global const uint* band0, __global const uint* band1, __global const uint* band2,
                                __global const uint* band3, __global const uint* band4, __global const uint* band5,
                                __global const uint* band6, __global const uint* band7, uint band_offset_words,
                                uint band_stride_words, __global const uchar* classes, uint class_offset,
                                uint class_stride, __global float* weighted, uint weighted_offset,
                                uint weighted_stride, __global float* kinds, uint kinds_offset, uint kinds_stride,
                                int width, int height) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const uint at = band_offset_words + (uint)y * band_stride_words + (uint)x;
  uint points = band0[at];
#if BANDS > 1
  points += band1[at];
#endif
#if BANDS > 2
  points += band2[at];
#endif
#if BANDS > 3
  points += band3[at];
#endif
#if BANDS > 4
  points += band4[at];
#endif
#if BANDS > 5
  points += band5[at];
#endif
#if BANDS > 6
  points += band6[at];
#endif
#if BANDS > 7
  points += band7[at];
#endif
  const uchar c = PARVIS_CONST_ROW(uchar, classes, class_offset, class_stride, y)[x];
  const float p = (float)points;
  __global float* w = PARVIS_ROW(float, weighted, weighted_offset, weighted_stride, y) + 3 * x;
  __global float* k = PARVIS_ROW(float, kinds, kinds_offset, kinds_stride, y) + 3 * x;
  w[0] = p * (float)x;
  w[1] = p * (float)y;
  w[2] = p;
  k[0] = c == 2 ? 1.0f : 0.0f;
  k[1] = c == 3 ? 1.0f : 0.0f;
  k[2] = c == 1 ? 1.0f : 0.0f;
}
