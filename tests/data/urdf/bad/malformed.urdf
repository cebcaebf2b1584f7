<?xml version="1.0"?>
<!-- tests/model/test_urdf.cpp: not well-formed XML -->
<robot name="two">
  <link name="base">
</robot>
