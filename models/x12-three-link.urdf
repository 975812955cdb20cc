<?xml version="1.0"?>
<!--
  x12-three-link: written by slung_models::generator.
  3 cable link(s), total mass 1.63 kg, hover thrust 15.9903 N.
  Conventions (models/README.md): URDF z up, body x forward / y left / z up; each
  cable link's frame origin is its inboard spherical joint, its point mass (inertial
  origin) at (0, 0, -c), the next joint at (0, 0, -l).
-->
<robot name="x12-three-link">
  <slung:vehicle xmlns:slung="urn:slung:vehicle:1" link="quadrotor">
    <slung:rotors arm_length="0.2" torque_coefficient="0.013" thrust_min="0" thrust_max="6.0">
      <slung:rotor index="1" axis="+x" spin="cw"/>
      <slung:rotor index="2" axis="-y" spin="ccw"/>
      <slung:rotor index="3" axis="-x" spin="cw"/>
      <slung:rotor index="4" axis="+y" spin="ccw"/>
    </slung:rotors>
  </slung:vehicle>

  <link name="quadrotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.012" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.021"/>
    </inertial>
  </link>

  <joint name="joint1" type="spherical">
    <parent link="quadrotor"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>

  <joint name="joint2" type="spherical">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>

  <joint name="joint3" type="spherical">
    <parent link="link2"/>
    <child link="payload"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <link name="payload">
    <inertial>
      <origin xyz="0 0 -0.4" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
