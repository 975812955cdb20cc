<?xml version="1.0"?>
<!--
  ch3-five-link: the vehicle of thesis §3.5, a quadrotor with a flexible cable modelled as
  five links.

  Quadrotor: m = 0.5 kg, J = diag[0.557, 0.557, 1.05] x 1e-2 kg m^2. §3.5 gives no rotor
  data, so the file has no <slung:rotors>.
  Cable: five identical links, m_i = 0.1 kg, l_i = 0.1 m; each link is a massless rod with
  a point mass at its outboard end, and the last mass is the payload (thesis Prop. 3.1).

  Each cable link's frame origin is its inboard spherical joint; its point mass (inertial
  origin) hangs at (0, 0, -0.1); the next joint sits at the same point. The last link's
  length is the depth of its point mass. Point masses have zero inertia.
  Conventions of slung URDF files: models/README.md. The generator (`slung model`, preset
  ch3) writes the same vehicle.
-->
<robot name="ch3-five-link">
  <slung:vehicle xmlns:slung="urn:slung:vehicle:1" link="quadrotor"/>

  <link name="quadrotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.557e-2" ixy="0" ixz="0" iyy="0.557e-2" iyz="0" izz="1.05e-2"/>
    </inertial>
  </link>

  <joint name="joint1" type="spherical">
    <parent link="quadrotor"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>

  <joint name="joint2" type="spherical">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>

  <joint name="joint3" type="spherical">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>

  <joint name="joint4" type="spherical">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>

  <joint name="joint5" type="spherical">
    <parent link="link4"/>
    <child link="payload"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="payload">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
