// Prepended to every parvis program. OpenCL C 1.2.
//
// The SPEC's float formulas are bit-reproducible only when evaluated as written: no contraction of
// a*b+c into a fused multiply-add.
#pragma OPENCL FP_CONTRACT OFF

// Images travel as (buffer, byte offset of pixel (0, 0), row stride in bytes), so a region of
// interest of a larger image needs no sub-buffer (whose offsets have alignment rules).
#define PARVIS_ROW(type, base, offset, stride, y) \
  ((__global type*)((__global uchar*)(base) + (offset) + (size_t)(y) * (stride)))
#define PARVIS_CONST_ROW(type, base, offset, stride, y) \
  ((__global const type*)((__global const uchar*)(base) + (offset) + (size_t)(y) * (stride)))
