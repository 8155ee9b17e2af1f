<?xml version="1.0"?>
<!--
  PUMA 560, Stanford CS225A course kit model (the default model).
  Source: the CS225A PUMA kit's parameter file puma560.prm (2007-08 kit); actuator torque limits
  as in the Stanford SAI2 PUMA model. Every number below is the kit's; SI units, radians.
  Format: docs/model-format.md.

  Links 1 and 3 break the triangle inequality as published (link 1: Ixx = Iyy = 0 < Izz = 0.35;
  link 3: 0.192 + 0.0154 < 0.212). They load with a warning and are built exactly: see
  docs/plant.md, "Non-realizable inertias".

  Exported by osclab export-urdf from puma560.yaml.
-->
<robot name="PUMA 560 (CS225A course kit)">
  <!-- effort="0" or velocity="0": no limit given (URDF requires both) -->
  <link name="base"/>
  <joint name="waist" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.7925244444" upper="2.7925244444" effort="97.6" velocity="0"/>
    <dynamics damping="10" friction="2.5"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="34.4"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.35"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0.2435 1.4910074779619026e-17" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.8920809444" upper="0.7504909444" effort="186.4" velocity="0"/>
    <dynamics damping="10" friction="2.5"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 -0.016" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 -0.0934" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6981311111" upper="4.1887866666" effort="89.4" velocity="0"/>
    <dynamics damping="5" friction="1.2"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 -0.143 0.014" rpy="0 0 0"/>
      <mass value="6.04"/>
      <inertia ixx="0.192" ixy="0" ixz="0" iyy="0.0154" iyz="0" izz="0.212"/>
    </inertial>
  </link>
  <joint name="wrist1" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="-0.0203 -0.4331 2.6519726435535932e-17" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2689261111" upper="3.14159" effort="24.2" velocity="0"/>
    <dynamics damping="1" friction="0.2"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 -0.019" rpy="0 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.0013"/>
    </inertial>
  </link>
  <joint name="wrist2" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453277777" upper="1.7453277777" effort="20.1" velocity="0"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="3e-04" ixy="0" ixz="0" iyy="3e-04" iyz="0" izz="4e-04"/>
    </inertial>
  </link>
  <joint name="wrist3" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.6425718888" upper="4.6425718888" effort="21.3" velocity="0"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="4e-05"/>
    </inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="link6"/>
    <child link="tool"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.02"/>
    </inertial>
  </link>
</robot>
