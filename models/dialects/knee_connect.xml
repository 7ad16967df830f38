<!-- A Cassie-like knee: thigh, shin and tarsus on parallel hinges, and an Achilles rod,
     a free top-level body held at both ends by <connect> equalities (ball joints).
     URDF+ equivalent: knee_connect.urdf. -->
<mujoco model="knee_connect">
  <worldbody>
    <body name="thigh">
      <joint name="hip_pitch" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.03"/>
      <body name="shin" pos="0 0 -0.5">
        <joint name="knee" type="hinge" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.03"/>
        <body name="tarsus" pos="0 0 -0.5">
          <joint name="ankle" type="hinge" axis="0 1 0"/>
          <geom type="capsule" fromto="0 0 0 0.1 0 -0.4" size="0.03"/>
        </body>
      </body>
    </body>
    <body name="achilles_rod" pos="0.08 0 -0.05">
      <freejoint name="rod_free"/>
      <geom type="capsule" fromto="0 0 0 -0.14 0 -0.91" size="0.01"/>
    </body>
  </worldbody>
  <equality>
    <connect name="rod_top" body1="achilles_rod" body2="thigh" anchor="0 0 0"/>
    <connect name="rod_heel" body1="achilles_rod" body2="tarsus" anchor="-0.14 0 -0.91"/>
  </equality>
  <actuator>
    <motor joint="hip_pitch"/>
    <motor joint="knee"/>
  </actuator>
</mujoco>
