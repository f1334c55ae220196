<!-- Simplified iCub (thesis §4.2, appendix A.3): torso, head with pan/tilt, eyes with pan/tilt
     carrying two cameras (stereo baseline 68 mm), and one right arm (shoulder yaw/pitch, elbow)
     ending in a yellow hand. Joints are driven kinematically by pschema.body.gaze; links are in
     geom group 2, which the eye cameras do not render. -->
<mujoco>
  <worldbody>
    <body name="torso" pos="0 -0.05 0.2">
      <geom name="torso_geom" type="box" size="0.1 0.05 0.2" class="link"/>
    </body>
    <body name="head" pos="0 0 0.55" gravcomp="1">
      <joint name="head_pan" type="hinge" axis="0 0 1" range="-70 70"/>
      <joint name="head_tilt" type="hinge" axis="1 0 0" range="-75 30"/>
      <geom name="head_geom" type="sphere" size="0.06" class="link"/>
      <body name="eyes" pos="0 0.05 0" gravcomp="1">
        <inertial pos="0 0 0" mass="0.02" diaginertia="1e-5 1e-5 1e-5"/>
        <joint name="eye_pan" type="hinge" axis="0 0 1" range="-50 50"/>
        <joint name="eye_tilt" type="hinge" axis="1 0 0" range="-50 50"/>
        <camera name="left_eye" pos="-0.034 0 0" xyaxes="1 0 0 0 0 1" fovy="80"/>
        <camera name="right_eye" pos="0.034 0 0" xyaxes="1 0 0 0 0 1" fovy="80"/>
      </body>
    </body>
    <body name="upper_arm" pos="0.14 0.02 0.32" gravcomp="1">
      <joint name="shoulder_yaw" type="hinge" axis="0 0 1" range="-80 80"/>
      <joint name="shoulder_pitch" type="hinge" axis="1 0 0" range="-90 35"/>
      <geom name="upper_link" class="link" fromto="0 0 0 0 0.24 0" size="0.025"/>
      <body name="forearm" pos="0 0.24 0" gravcomp="1">
        <joint name="elbow" type="hinge" axis="1 0 0" range="-130 0"/>
        <geom name="fore_link" class="link" fromto="0 0 0 0 0.22 0" size="0.02"/>
        <body name="hand" pos="0 0.24 0" gravcomp="1">
          <!-- the SMC simulates touch when the hand is within 6 mm of a block (§4.2: no force) -->
          <geom name="hand_geom" type="sphere" size="0.012" rgba="0.95 0.9 0.05 1" group="1"
                contype="0" conaffinity="0" mass="0.05"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
