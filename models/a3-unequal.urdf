<?xml version="1.0"?>
<!--
  a3-unequal: written by slung_models::generator.
  Run: slung model - -vehicles 3 (the assembly form).
  Payload "payload": solid box 0.6 x 0.6 x 0.1 m (along b1, b2, b3), inertia computed from
  the shape.
  3 quadrotor(s), 6 cable link(s), total mass 2.335 kg, total hover thrust 22.90635 N.
  Conventions (models/README.md, "Assemblies"): URDF z up; the payload is the root
  link; each cable is a chain of spherical joints payload -> link n -> ... -> link 1 ->
  quadrotor (a leaf joined at its centre of mass). A cable link's frame origin is its
  payload-side joint, where its point mass sits; the joint toward the vehicle is at
  (0, 0, +l).
-->
<robot name="a3-unequal">
  <slung:assembly xmlns:slung="urn:slung:vehicle:1" payload="payload">
    <slung:vehicle link="quadrotor1"/>
    <slung:vehicle link="quadrotor2"/>
    <slung:vehicle link="quadrotor3"/>
  </slung:assembly>

  <link name="payload">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.012333333333333333" ixy="0" ixz="0" iyy="0.012333333333333333" iyz="0" izz="0.023999999999999997"/>
    </inertial>
  </link>

  <!-- cable 1: 1 link(s) up to quadrotor1 -->
  <joint name="cable1_link1_joint" type="spherical">
    <parent link="payload"/>
    <child link="cable1_link1"/>
    <origin xyz="0.3 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="cable1_link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="quadrotor1_joint" type="spherical">
    <parent link="cable1_link1"/>
    <child link="quadrotor1"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
  </joint>
  <link name="quadrotor1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.007"/>
    </inertial>
  </link>

  <!-- cable 2: 2 link(s) up to quadrotor2 -->
  <joint name="cable2_link2_joint" type="spherical">
    <parent link="payload"/>
    <child link="cable2_link2"/>
    <origin xyz="-0.15 -0.26 0.05" rpy="0 0 0"/>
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
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
  </joint>
  <link name="cable2_link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="quadrotor2_joint" type="spherical">
    <parent link="cable2_link1"/>
    <child link="quadrotor2"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
  </joint>
  <link name="quadrotor2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.007"/>
    </inertial>
  </link>

  <!-- cable 3: 3 link(s) up to quadrotor3 -->
  <joint name="cable3_link3_joint" type="spherical">
    <parent link="payload"/>
    <child link="cable3_link3"/>
    <origin xyz="-0.15 0.26 0.05" rpy="0 0 0"/>
  </joint>
  <link name="cable3_link3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="cable3_link2_joint" type="spherical">
    <parent link="cable3_link3"/>
    <child link="cable3_link2"/>
    <origin xyz="0 0 0.35" rpy="0 0 0"/>
  </joint>
  <link name="cable3_link2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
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
      <mass value="0.02"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="quadrotor3_joint" type="spherical">
    <parent link="cable3_link1"/>
    <child link="quadrotor3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
  </joint>
  <link name="quadrotor3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.007"/>
    </inertial>
  </link>
</robot>
