<!-- Adept arm, simplified (thesis §4.1, Fig. 4.4): a planar 2-joint arm on a vertical back-plane
     at y = 0 whose finger moves just above the table; a lift joint pitches the arm plane upward
     (the pointing plane, Fig. 4.4b) when the elbow is at the outer limit of the envelope.
     The arm is driven kinematically (pschema.body.generic, spec in robot.yaml); links are in geom group 2, which the
     perception camera does not render (only the finger marker and the blocks are blobs). -->
<mujoco>
  <worldbody>
    <body name="backplane" pos="0 -0.03 0.3">
      <geom name="backplane_geom" type="box" size="0.6 0.02 0.3" rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0" group="2"/>
    </body>
    <body name="shoulder" pos="0 0 0.054" gravcomp="1">
      <joint name="j1" type="hinge" axis="0 0 1" range="-180 180"/>
      <geom name="shoulder_geom" type="cylinder" size="0.04 0.03" class="link"/>
      <body name="lift" gravcomp="1">
        <joint name="lift" type="hinge" axis="0 -1 0" range="0 35"/>
        <geom name="upper_link" class="link" fromto="0 0 0.03 0.35 0 0.03" size="0.015"/>
        <body name="forearm" pos="0.35 0 0" gravcomp="1">
          <joint name="j2" type="hinge" axis="0 0 1" range="0 155"/>
          <geom name="fore_link" class="link" fromto="0 0 0.03 0.35 0 0.03" size="0.012"/>
          <body name="finger" pos="0.35 0 0" gravcomp="1">
            <geom name="finger_rod" class="link" fromto="0 0 0.03 0 0 0.012" size="0.005"/>
            <!-- touch sensing: the finger senses a block within 6 mm (pschema.body.scene.Physics.touching); it exerts no force. -->
            <geom name="finger_tip" type="sphere" size="0.012" rgba="0.9 0.1 0.9 1" group="1"
                  contype="0" conaffinity="0" mass="0.01"/>
            <site name="finger_site" size="0.005"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
