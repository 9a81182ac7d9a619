%YAML:1.0
  m: 9
ob--
  b