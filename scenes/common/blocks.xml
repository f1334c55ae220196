<!-- The coloured blocks shared by both scenes; objects are identified by colour (§4.1).
     Blocks start parked on the floor outside every camera's view; the caregiver places them. -->
<mujoco>
  <worldbody>
    <body name="blue" pos="3.0 3.0 -0.73">
      <freejoint name="blue_free"/>
      <geom name="blue_geom" class="block" rgba="0.05 0.15 0.95 1"/>
    </body>
    <body name="red" pos="3.2 3.0 -0.73">
      <freejoint name="red_free"/>
      <geom name="red_geom" class="block" rgba="0.95 0.05 0.05 1"/>
    </body>
    <body name="green" pos="3.4 3.0 -0.73">
      <freejoint name="green_free"/>
      <geom name="green_geom" class="block" rgba="0.05 0.85 0.1 1"/>
    </body>
    <body name="orange" pos="3.6 3.0 -0.73">
      <freejoint name="orange_free"/>
      <geom name="orange_geom" class="block" rgba="1.0 0.45 0.0 1"/>
    </body>
    <body name="purple" pos="3.8 3.0 -0.73">
      <freejoint name="purple_free"/>
      <geom name="purple_geom" class="block" rgba="0.5 0.05 0.9 1"/>
    </body>
    <!-- Another agent's hand (Exp. 13): a mocap body the caregiver moves onto an object. -->
    <body name="other_hand" mocap="true" pos="3.0 3.5 -0.6">
      <geom name="other_hand_geom" type="sphere" size="0.015" rgba="0.05 0.85 0.9 1" group="1"
            contype="0" conaffinity="0"/>
    </body>
    <!-- The caregiver's visible arm (issue 26, §6.2.5, docs/OBSERVING.md): a forearm and two
         fingers, mocap bodies the caregiver drives kinematically when a curriculum asks for a
         visible other agent (`other_agent: {act: ..., hand: visible}`). Skin-coloured (too
         unsaturated to be a colour blob) in geom group 0, so the robot's cameras see it in
         their frames while perception still reports only the cyan palm above. Parked off the
         table and not colliding until an act (a push) switches the fingers' collisions on. -->
    <body name="other_arm" mocap="true" pos="3.0 3.8 -0.6">
      <geom name="other_forearm" type="capsule" fromto="0 0 0 0 0.22 0.12" size="0.012"
            rgba="0.85 0.7 0.6 1" group="0" contype="0" conaffinity="0"/>
    </body>
    <body name="other_finger_l" mocap="true" pos="3.1 3.8 -0.6">
      <geom name="other_finger_l_geom" type="box" size="0.004 0.008 0.016" rgba="0.85 0.7 0.6 1"
            group="0" contype="0" conaffinity="0"/>
    </body>
    <body name="other_finger_r" mocap="true" pos="3.2 3.8 -0.6">
      <geom name="other_finger_r_geom" type="box" size="0.004 0.008 0.016" rgba="0.85 0.7 0.6 1"
            group="0" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
</mujoco>
