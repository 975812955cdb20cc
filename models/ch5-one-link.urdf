<?xml version="1.0"?>
<!--
  ch5-one-link: the experiment of thesis Ch. 5, "Payload Stabilization with one Quadrotor".

  Quadrotor: 0.791 kg ("the weight of the entire UAV system ... including one battery"),
  J = diag[0.56, 0.56, 1.05] x 1e-2 kg m^2, d = 0.169 m, c_tf = 0.1056 m.
  Rotor thrust limit: Ch. 5 prints none. This file uses the 3.2 N per rotor of §2.5, the
  same laboratory vehicle and motors; hover of the whole vehicle needs 8.11 N of 12.8 N.
  Cable: one link of 0.7 m with the 0.036 kg payload at its end (a point mass with zero
  inertia).

  Conventions of slung URDF files: models/README.md.
-->
<robot name="ch5-one-link">
  <slung:vehicle xmlns:slung="urn:slung:vehicle:1" link="quadrotor">
    <!-- Thesis §2.1 layout, URDF body frame, spin seen from above. -->
    <slung:rotors arm_length="0.169" torque_coefficient="0.1056" thrust_min="0" thrust_max="3.2">
      <slung:rotor index="1" axis="+x" spin="cw"/>
      <slung:rotor index="2" axis="-y" spin="ccw"/>
      <slung:rotor index="3" axis="-x" spin="cw"/>
      <slung:rotor index="4" axis="+y" spin="ccw"/>
    </slung:rotors>
  </slung:vehicle>

  <link name="quadrotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.791"/>
      <inertia ixx="0.56e-2" ixy="0" ixz="0" iyy="0.56e-2" iyz="0" izz="1.05e-2"/>
    </inertial>
  </link>

  <joint name="joint1" type="spherical">
    <parent link="quadrotor"/>
    <child link="payload"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="payload">
    <inertial>
      <origin xyz="0 0 -0.7" rpy="0 0 0"/>
      <mass value="0.036"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
