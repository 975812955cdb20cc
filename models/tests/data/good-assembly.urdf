<?xml version="1.0"?>
<robot name="two">
  <slung:assembly xmlns:slung="urn:slung:vehicle:1" payload="box">
    <slung:vehicle link="qa">
      <slung:rotors arm_length="0.169" torque_coefficient="0.1056" thrust_max="3.2">
        <slung:rotor index="1" axis="+x" spin="cw"/>
        <slung:rotor index="2" axis="-y" spin="ccw"/>
        <slung:rotor index="3" axis="-x" spin="cw"/>
        <slung:rotor index="4" axis="+y" spin="ccw"/>
      </slung:rotors>
    </slung:vehicle>
    <slung:vehicle link="qb"/>
  </slung:assembly>
  <link name="box">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <joint name="ja2" type="spherical">
    <parent link="box"/>
    <child link="a2"/>
    <origin xyz="0.3 0.4 0.1"/>
  </joint>
  <link name="a2">
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="ja1" type="spherical">
    <parent link="a2"/>
    <child link="a1"/>
    <origin xyz="0 0 0.2"/>
  </joint>
  <link name="a1">
    <inertial>
      <mass value="0.02"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="jqa" type="spherical">
    <parent link="a1"/>
    <child link="qa"/>
    <origin xyz="0 0 0.3"/>
  </joint>
  <link name="qa">
    <inertial>
      <mass value="0.755"/>
      <inertia ixx="0.00557" ixy="0" ixz="0" iyy="0.00557" iyz="0" izz="0.0105"/>
    </inertial>
  </link>
  <joint name="jb1" type="spherical">
    <parent link="box"/>
    <child link="b1"/>
    <origin xyz="-0.3 -0.4 0.1"/>
  </joint>
  <link name="b1">
    <inertial>
      <mass value="0.03"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="jqb" type="spherical">
    <parent link="b1"/>
    <child link="qb"/>
    <origin xyz="0 0 0.5"/>
  </joint>
  <link name="qb">
    <inertial>
      <mass value="0.8"/>
      <inertia ixx="0.006" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.011"/>
    </inertial>
  </link>
</robot>
