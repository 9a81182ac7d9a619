# HSV boxes of parvis_lut's test (OpenCV 8-bit HSV, H 0..179)
ball:            # orange
  - [5, 35, 110, 255, 90, 255]     # h_lo h_hi s_lo s_hi v_lo v_hi

field:
  - [35, 90, 60, 255, 40, 255]
red:  # a hue range through 0
  - [170, 10, 100, 255, 50, 255]
