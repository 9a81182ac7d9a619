// Object point determination (SPEC section 7): one work item per grid cell.
// parvis-variants: -cl-fp32-correctly-rounded-divide-sqrt
//
// The launcher adds -cl-fp32-correctly-rounded-divide-sqrt where the device supports it, so that
// sqrt and d / 1000 round like the CPU body's and a count right at a threshold gets the same answer.

inline bool band_present(uint count, float d, float threshold, int compensate) {
  if (count == 0) return false;
  const float n = (float)count;
  if (!compensate) return n >= threshold;
  const float q = d / 1000.0f;
  return (n * q) * q >= threshold;
}

__kernel void object_points(__global const uint* low, uint low_offset, uint low_stride, __global const uint* mid,
                            uint mid_offset, uint mid_stride, __global const uint* high, uint high_offset,
                            uint high_stride, int cols, int rows, float cell, float x_max, float y_max, float camera_x,
                            float camera_y, float t_low, float t_mid, float t_high, int compensate, uint object_classes,
                            __global uchar* classes, uint classes_offset, uint classes_stride, __global uchar* objects,
                            uint objects_offset, uint objects_stride) {
  const int c = get_global_id(0);
  const int r = get_global_id(1);
  if (c >= cols || r >= rows) return;
  const float x = x_max - ((float)r + 0.5f) * cell;
  const float dx = x - camera_x;
  const float y = y_max - ((float)c + 0.5f) * cell;
  const float dy = y - camera_y;
  const float dist = sqrt(dx * dx + dy * dy);
  const float d = dist > 300.0f ? dist : 300.0f;
  const bool l = band_present(PARVIS_CONST_ROW(uint, low, low_offset, low_stride, r)[c], d, t_low, compensate);
  const bool m = band_present(PARVIS_CONST_ROW(uint, mid, mid_offset, mid_stride, r)[c], d, t_mid, compensate);
  const bool h = band_present(PARVIS_CONST_ROW(uint, high, high_offset, high_stride, r)[c], d, t_high, compensate);
  const uint code = h ? ((l || m) ? 3u : 4u) : (m ? 2u : (l ? 1u : 0u));
  PARVIS_ROW(uchar, classes, classes_offset, classes_stride, r)[c] = (uchar)code;
  PARVIS_ROW(uchar, objects, objects_offset, objects_stride, r)[c] = (uchar)((object_classes >> code) & 1u);
}
