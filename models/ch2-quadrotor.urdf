<?xml version="1.0"?>
<!--
  ch2-quadrotor: the quadrotor of thesis §2.5 (flip maneuver), no cable.

  m = 0.755 kg, d = 0.169 m, c_tf = 0.1056, rotor thrust limit 3.2 N (§2.5: "the maximum
  thrust at each rotor is given by f_i,max = 3.2 N").

  Inertia. The thesis prints, in its body frame (b1 forward, b2 right, b3 down), x 1e-2 kg m^2:
      [ 5.5711    0.0618   -0.0251  ]
      [ 0.06177   5.5757    0.0101  ]
      [-0.02502   0.01007   1.05053 ]
  which is not exactly symmetric. slung uses the mean of each off-diagonal pair:
      J12 = 0.061785, J13 = -0.02506, J23 = 0.010085 (x 1e-2).
  URDF is z up (body x forward, y left, z up): J_urdf = T J T with T = diag(1, -1, -1),
  so the products with x change sign:
      ixy = -J12, ixz = -J13, iyz = +J23.

  Conventions of slung URDF files: models/README.md.
-->
<robot name="ch2-quadrotor">
  <slung:vehicle xmlns:slung="urn:slung:vehicle:1" link="quadrotor">
    <!-- Thesis §2.1 layout, URDF body frame, spin seen from above: rotors on +b1 = +x,
         +b2 = -y, -b1 = -x, -b2 = +y; tau_i = (-1)^i c_tf f_i about b3 (down), so rotors
         1 and 3 turn clockwise, 2 and 4 counter-clockwise. -->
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
      <mass value="0.755"/>
      <inertia ixx="5.5711e-2" ixy="-0.061785e-2" ixz="0.02506e-2"
               iyy="5.5757e-2" iyz="0.010085e-2" izz="1.05053e-2"/>
    </inertial>
  </link>
</robot>
