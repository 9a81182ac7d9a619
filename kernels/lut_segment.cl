// Colour look-up-table segmentation (SPEC section 2): one class mask per pixel.
// parvis-variants: -DCHANNELS=3 | -DCHANNELS=4
//
// CHANNELS is 3 (BGR, RGB) or 4 (BGRX); the fourth byte is never read. The table index packs the
// top bits of the three channels; shifts are kernel arguments so one binary serves every table.

__kernel void lut_segment(__global const uchar* src, uint src_offset, uint src_stride,
                          __global const uchar* table, uint shift0, uint shift1, uint shift2,
                          uint bits12, uint bits2,
                          __global uchar* dst, uint dst_offset, uint dst_stride,
                          int width, int height, uint class_bit) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  __global const uchar* p = PARVIS_CONST_ROW(uchar, src, src_offset, src_stride, y) + x * CHANNELS;
  const uint index = ((uint)(p[0] >> shift0) << bits12) | ((uint)(p[1] >> shift1) << bits2) | (uint)(p[2] >> shift2);
  const uchar classes = table[index];
  // class_bit == 0 writes the class mask; otherwise a 0/255 mask of that one class.
  const uchar out = class_bit == 0 ? classes : ((classes & class_bit) ? (uchar)255 : (uchar)0);
  PARVIS_ROW(uchar, dst, dst_offset, dst_stride, y)[x] = out;
}
