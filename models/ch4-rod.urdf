<?xml version="1.0"?>
<!--
  ch4-rod: written by slung_models::generator.
  Thesis section 4.5, third case ("Two Quadrotors Stabilizing a Rod").
  slung's choice: the thesis gives no rod numbers; a 0.5 kg rod of 1.0 m along b1, radius
  0.01 m, held at its ends rho = [+-0.5, 0, 0] m by one 0.05 kg, 1.0 m link per quadrotor.
  slung's choice: a thin rod has no moment about its axis; it gets the solid cylinder's
  0.5 m r^2 = 2.5e-5 kg m^2 so that both plants can integrate it.
  Payload "payload": rod along b1: solid cylinder of length 1.0 m, radius 0.01 m, inertia
  computed from the shape.
  2 quadrotor(s), 2 cable link(s), total mass 2.11 kg, total hover thrust 20.6991 N.
  Conventions (models/README.md, "Assemblies"): URDF z up; the payload is the root
  link; each cable is a chain of spherical joints payload -> link n -> ... -> link 1 ->
  quadrotor (a leaf joined at its centre of mass). A cable link's frame origin is its
  payload-side joint, where its point mass sits; the joint toward the vehicle is at
  (0, 0, +l).
-->
<robot name="ch4-rod">
  <slung:assembly xmlns:slung="urn:slung:vehicle:1" payload="payload">
    <slung:vehicle link="quadrotor1"/>
    <slung:vehicle link="quadrotor2"/>
  </slung:assembly>

  <link name="payload">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="2.5e-5" ixy="0" ixz="0" iyy="0.04167916666666666" iyz="0" izz="0.04167916666666666"/>
    </inertial>
  </link>

  <!-- cable 1: 1 link(s) up to quadrotor1 -->
  <joint name="cable1_link1_joint" type="spherical">
    <parent link="payload"/>
    <child link="cable1_link1"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
  </joint>
  <link name="cable1_link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="quadrotor1_joint" type="spherical">
    <parent link="cable1_link1"/>
    <child link="quadrotor1"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
  </joint>
  <link name="quadrotor1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.755"/>
      <inertia ixx="0.00557" ixy="0" ixz="0" iyy="0.00557" iyz="0" izz="0.0105"/>
    </inertial>
  </link>

  <!-- cable 2: 1 link(s) up to quadrotor2 -->
  <joint name="cable2_link1_joint" type="spherical">
    <parent link="payload"/>
    <child link="cable2_link1"/>
    <origin xyz="-0.5 0 0" rpy="0 0 0"/>
  </joint>
  <link name="cable2_link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="quadrotor2_joint" type="spherical">
    <parent link="cable2_link1"/>
    <child link="quadrotor2"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
  </joint>
  <link name="quadrotor2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.755"/>
      <inertia ixx="0.00557" ixy="0" ixz="0" iyy="0.00557" iyz="0" izz="0.0105"/>
    </inertial>
  </link>
</robot>
