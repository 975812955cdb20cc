<?xml version="1.0"?>
<robot name="test-vehicle">
  <slung:vehicle xmlns:slung="urn:slung:vehicle:1" link="quad">
    <slung:rotors arm_length="0.169" torque_coefficient="0.1056" thrust_max="3.2">
      <slung:rotor index="1" axis="+x" spin="cw"/>
      <slung:rotor index="2" axis="-y" spin="ccw"/>
      <slung:rotor index="3" axis="-x" spin="cw"/>
      <slung:rotor index="4" axis="+y" spin="ccw"/>
    </slung:rotors>
  </slung:vehicle>
  <link name="quad">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.00557" ixy="0" ixz="0" iyy="0.00557" iyz="0" izz="0.0105"/>
    </inertial>
  </link>
  <joint name="j1" type="spherical">
    <parent link="quad"/>
    <child link="rope"/>
    <origin xyz="0 0 0"/>
  </joint>
  <link name="rope">
    <inertial>
      <origin xyz="0 0 -0.3"/>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="j2" type="spherical">
    <parent link="rope"/>
    <child link="payload"/>
    <origin xyz="0 0 -0.3"/>
  </joint>
  <link name="payload">
    <inertial>
      <origin xyz="0 0 -0.2"/>
      <mass value="0.2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
