<?xml version="1.0"?>
<!-- Written to mimic what ROS description packages ship: package:// meshes (upper-case .STL,
     ASCII and binary STL, COLLADA), continuous wheels without <limit>, a mimic finger, a fixed
     sensor mast, velocity="0" on a mimic joint, links without collision geometry. -->
<robot name="acme_gripper_bot">
  <link name="base_footprint"/>
  <link name="chassis_link">
    <visual><geometry><box size="0.5 0.4 0.2"/></geometry></visual>
    <collision>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><mesh filename="package://acme_gripper_description/meshes/collision/chassis.stl"/></geometry>
    </collision>
  </link>
  <joint name="chassis_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="chassis_link"/>
  </joint>
  <link name="left_wheel_link">
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.04"/></geometry>
    </collision>
  </link>
  <link name="right_wheel_link">
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="chassis_link"/>
    <child link="left_wheel_link"/>
    <origin xyz="0 0.23 0.08" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="chassis_link"/>
    <child link="right_wheel_link"/>
    <origin xyz="0 -0.23 0.08" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="mast_link">
    <collision>
      <geometry><mesh filename="package://acme_gripper_description/meshes/collision/camera_mast.dae"/></geometry>
    </collision>
  </link>
  <joint name="mast_joint" type="fixed">
    <parent link="chassis_link"/>
    <child link="mast_link"/>
    <origin xyz="-0.2 0 0.25" rpy="0 0 0"/>
  </joint>
  <link name="gripper_link">
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.1 0.12 0.04"/></geometry>
    </collision>
  </link>
  <joint name="gripper_lift_joint" type="prismatic">
    <parent link="chassis_link"/>
    <child link="gripper_link"/>
    <origin xyz="0.2 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.3" velocity="0.2" effort="50"/>
  </joint>
  <link name="left_finger_link">
    <collision>
      <geometry><mesh filename="package://acme_gripper_description/meshes/collision/FINGER.STL" scale="1 1 0.5"/></geometry>
    </collision>
  </link>
  <link name="right_finger_link">
    <collision>
      <geometry><mesh filename="package://acme_gripper_description/meshes/collision/FINGER.STL" scale="1 1 0.5"/></geometry>
    </collision>
  </link>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="gripper_link"/>
    <child link="left_finger_link"/>
    <origin xyz="0 0.02 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.05" effort="10"/>
  </joint>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="gripper_link"/>
    <child link="right_finger_link"/>
    <origin xyz="0 -0.02 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.04" upper="0" velocity="0" effort="10"/>
    <mimic joint="left_finger_joint" multiplier="-1" offset="0"/>
  </joint>
</robot>
