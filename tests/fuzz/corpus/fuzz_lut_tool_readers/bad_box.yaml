# the second box has five numbers
ball:
  - [5, 35, 110, 255, 90, 255]
  - [5, 35, 110, 255, 90]
