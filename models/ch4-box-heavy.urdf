<?xml version="1.0"?>
<!--
  ch4-box-heavy: written by slung_models::generator.
  Thesis section 4.5, second case ("Payload Stabilization with Large Initial Attitude
  Errors").
  slung's choice: the thesis does not restate rho_i for this box; the cables are at its
  top corners [+-0.5, +-0.6, -0.1] m (thesis frame), as in the first case.
  Payload "payload": solid box 1.0 x 1.2 x 0.2 m (along b1, b2, b3), inertia computed from
  the shape.
  4 quadrotor(s), 20 cable link(s), total mass 4.22 kg, total hover thrust 41.3982 N.
  Conventions (models/README.md, "Assemblies"): URDF z up; the payload is the root
  link; each cable is a chain of spherical joints payload -> link n -> ... -> link 1 ->
  quadrotor (a leaf joined at its centre of mass). A cable link's frame origin is its
  payload-side joint, where its point mass sits; the joint toward the vehicle is at
  (0, 0, +l).
-->
<robot name="ch4-box-heavy">
  <slung:assembly xmlns:slung="urn:slung:vehicle:1" payload="payload">
    <slung:vehicle link="quadrotor1"/>
    <slung:vehicle link="quadrotor2"/>
    <slung:vehicle link="quadrotor3"/>
    <slung:vehicle link="quadrotor4"/>
  </slung:assembly>

  <link name="payload">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.12333333333333334" ixy="0" ixz="0" iyy="0.08666666666666667" iyz="0" izz="0.20333333333333334"/>
    </inertial>
  </link>

  <!-- cable 1: 5 link(s) up to quadrotor1 -->
  <joint name="cable1_link5_joint" type="spherical">
    <parent link="payload"/>
    <child link="cable1_link5"/>
    <origin xyz="0.5 0.6 0.1" rpy="0 0 0"/>
  </joint>
  <link name="cable1_link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable1_link4_joint" type="spherical">
    <parent link="cable1_link5"/>
    <child link="cable1_link4"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable1_link4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable1_link3_joint" type="spherical">
    <parent link="cable1_link4"/>
    <child link="cable1_link3"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable1_link3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable1_link2_joint" type="spherical">
    <parent link="cable1_link3"/>
    <child link="cable1_link2"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable1_link2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable1_link1_joint" type="spherical">
    <parent link="cable1_link2"/>
    <child link="cable1_link1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable1_link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="quadrotor1_joint" type="spherical">
    <parent link="cable1_link1"/>
    <child link="quadrotor1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="quadrotor1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.755"/>
      <inertia ixx="0.00557" ixy="0" ixz="0" iyy="0.00557" iyz="0" izz="0.0105"/>
    </inertial>
  </link>

  <!-- cable 2: 5 link(s) up to quadrotor2 -->
  <joint name="cable2_link5_joint" type="spherical">
    <parent link="payload"/>
    <child link="cable2_link5"/>
    <origin xyz="0.5 -0.6 0.1" rpy="0 0 0"/>
  </joint>
  <link name="cable2_link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable2_link4_joint" type="spherical">
    <parent link="cable2_link5"/>
    <child link="cable2_link4"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable2_link4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable2_link3_joint" type="spherical">
    <parent link="cable2_link4"/>
    <child link="cable2_link3"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable2_link3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable2_link2_joint" type="spherical">
    <parent link="cable2_link3"/>
    <child link="cable2_link2"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable2_link2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable2_link1_joint" type="spherical">
    <parent link="cable2_link2"/>
    <child link="cable2_link1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable2_link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="quadrotor2_joint" type="spherical">
    <parent link="cable2_link1"/>
    <child link="quadrotor2"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="quadrotor2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.755"/>
      <inertia ixx="0.00557" ixy="0" ixz="0" iyy="0.00557" iyz="0" izz="0.0105"/>
    </inertial>
  </link>

  <!-- cable 3: 5 link(s) up to quadrotor3 -->
  <joint name="cable3_link5_joint" type="spherical">
    <parent link="payload"/>
    <child link="cable3_link5"/>
    <origin xyz="-0.5 0.6 0.1" rpy="0 0 0"/>
  </joint>
  <link name="cable3_link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable3_link4_joint" type="spherical">
    <parent link="cable3_link5"/>
    <child link="cable3_link4"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable3_link4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable3_link3_joint" type="spherical">
    <parent link="cable3_link4"/>
    <child link="cable3_link3"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable3_link3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable3_link2_joint" type="spherical">
    <parent link="cable3_link3"/>
    <child link="cable3_link2"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable3_link2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable3_link1_joint" type="spherical">
    <parent link="cable3_link2"/>
    <child link="cable3_link1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable3_link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="quadrotor3_joint" type="spherical">
    <parent link="cable3_link1"/>
    <child link="quadrotor3"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="quadrotor3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.755"/>
      <inertia ixx="0.00557" ixy="0" ixz="0" iyy="0.00557" iyz="0" izz="0.0105"/>
    </inertial>
  </link>

  <!-- cable 4: 5 link(s) up to quadrotor4 -->
  <joint name="cable4_link5_joint" type="spherical">
    <parent link="payload"/>
    <child link="cable4_link5"/>
    <origin xyz="-0.5 -0.6 0.1" rpy="0 0 0"/>
  </joint>
  <link name="cable4_link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable4_link4_joint" type="spherical">
    <parent link="cable4_link5"/>
    <child link="cable4_link4"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable4_link4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable4_link3_joint" type="spherical">
    <parent link="cable4_link4"/>
    <child link="cable4_link3"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable4_link3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable4_link2_joint" type="spherical">
    <parent link="cable4_link3"/>
    <child link="cable4_link2"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable4_link2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable4_link1_joint" type="spherical">
    <parent link="cable4_link2"/>
    <child link="cable4_link1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="cable4_link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="quadrotor4_joint" type="spherical">
    <parent link="cable4_link1"/>
    <child link="quadrotor4"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="quadrotor4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.755"/>
      <inertia ixx="0.00557" ixy="0" ixz="0" iyy="0.00557" iyz="0" izz="0.0105"/>
    </inertial>
  </link>
</robot>
