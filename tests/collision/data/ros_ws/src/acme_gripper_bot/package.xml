<?xml version="1.0"?>
<!-- Test package mimicking a ROS description package: its name differs from its folder. -->
<package format="2">
  <name>acme_gripper_description</name>
  <version>1.0.0</version>
  <description>Real-world-style test robot for reflexplan's URDF reader.</description>
  <maintainer email="dev@reflexplan.invalid">reflexplan</maintainer>
  <license>MIT</license>
</package>
