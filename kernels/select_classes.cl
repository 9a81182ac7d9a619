// Class selection: 255 where the class mask has any of `bits`, else 0.

__kernel void select_classes(__global const uchar* src, uint src_offset, uint src_stride, uint bits,
                             __global uchar* dst, uint dst_offset, uint dst_stride, int width, int height) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= width || y >= height) return;
  const uchar in = PARVIS_CONST_ROW(uchar, src, src_offset, src_stride, y)[x];
  PARVIS_ROW(uchar, dst, dst_offset, dst_stride, y)[x] = (in & bits) ? (uchar)255 : (uchar)0;
}
