<?xml version="1.0"?>
<!-- A test arm for body/urdf.py, checked against DART's URDF loader (tests/body/test_urdf.py):
     a base fixed to the world, a shoulder with a turned joint frame and an off-axis axis, an upper
     arm whose inertial frame is turned and shifted (products of inertia), an elbow, a forearm
     drawn by a mesh, a prismatic carriage, a continuous wrist into a massless frame, a hand whose
     box is turned off its axes, and a massless tool frame. -->
<robot name="arm">
  <link name="world"/>

  <joint name="mount" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0.05 -0.02 0.6" rpy="0 0 0.4"/>
  </joint>

  <link name="base">
    <inertial>
      <origin xyz="0 0 -0.04"/>
      <mass value="3.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.025"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.5"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 1.5707963267948966"/>
      <geometry><box size="0.2 0.1 0.08"/></geometry>
    </collision>
  </link>

  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper_arm"/>
    <origin xyz="0.1 0.02 0.03" rpy="0.3 -0.5 0.7"/>
    <axis xyz="0 1 1"/>
    <limit lower="-1.5" upper="2.0" effort="50" velocity="3"/>
    <dynamics damping="0.2"/>
  </joint>

  <link name="upper_arm">
    <inertial>
      <origin xyz="0.01 -0.02 -0.14" rpy="0.2 0.4 -0.3"/>
      <mass value="1.8"/>
      <inertia ixx="0.012" ixy="0.0011" ixz="-0.0007" iyy="0.011" iyz="0.0005" izz="0.003"/>
    </inertial>
    <collision>
      <origin xyz="0 0.005 -0.15" rpy="0.1 0.2 0"/>
      <geometry><cylinder radius="0.035" length="0.28"/></geometry>
    </collision>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0 0 -0.3"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.5" effort="30" velocity="3"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="forearm">
    <inertial>
      <origin xyz="0 0 -0.12"/>
      <mass value="1.1"/>
      <inertia ixx="0.006" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1"/>
      <geometry><mesh filename="forearm.stl"/></geometry>
    </visual>
  </link>

  <joint name="slide" type="prismatic">
    <parent link="forearm"/>
    <child link="carriage"/>
    <origin xyz="0.03 0 -0.1" rpy="0 1.5707963267948966 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.05" upper="0.05" effort="10" velocity="0.5"/>
  </joint>

  <link name="carriage">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1.2e-4" iyz="0" izz="0.8e-4"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </visual>
  </link>

  <joint name="wrist" type="continuous">
    <parent link="forearm"/>
    <child link="wrist_frame"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0.5"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.05"/>
  </joint>

  <link name="wrist_frame"/>

  <joint name="palm" type="revolute">
    <parent link="wrist_frame"/>
    <child link="hand"/>
    <origin xyz="0 0 -0.02"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="5" velocity="3"/>
  </joint>

  <link name="hand">
    <inertial>
      <origin xyz="0 0.01 -0.05" rpy="0 0 0.3"/>
      <mass value="0.4"/>
      <inertia ixx="4e-4" ixy="1e-5" ixz="0" iyy="3e-4" iyz="-2e-5" izz="1.5e-4"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0.3 0 0"/>
      <geometry><box size="0.08 0.03 0.1"/></geometry>
    </collision>
  </link>

  <joint name="tool_mount" type="fixed">
    <parent link="hand"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.1" rpy="3.141592653589793 0 0"/>
  </joint>

  <link name="tool"/>
</robot>
