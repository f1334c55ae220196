<!-- Added to the official iCub's `head` (robot.yaml model.add): the URDF has no eye joints or
     cameras. Eyes with pan/tilt carrying two cameras, 68 mm baseline (thesis §4.2.1), written in
     table coordinates (x across, y towards the table, z up). -->
<mujoco>
  <worldbody>
    <body name="eyes">
      <inertial pos="0 0 0" mass="0.02" diaginertia="1e-5 1e-5 1e-5"/>
      <joint name="eye_pan" type="hinge" axis="0 0 1" range="-50 50"/>
      <joint name="eye_tilt" type="hinge" axis="1 0 0" range="-50 50"/>
      <camera name="left_eye" pos="-0.034 0 0" xyaxes="1 0 0 0 0 1" fovy="80"/>
      <camera name="right_eye" pos="0.034 0 0" xyaxes="1 0 0 0 0 1" fovy="80"/>
    </body>
  </worldbody>
</mujoco>
