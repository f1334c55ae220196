<!-- planar3: a 3-joint planar arm with a two-finger gripper over a table, seen by an overhead
     camera looking straight down. A robot defined only by this file and robot.yaml (no Python):
     see docs/ROBOTS.md. Links are in geom group 2 (not rendered by the perception camera);
     the yellow marker between the fingers is the effector the camera sees. -->
<mujoco model="planar3">
  <include file="../common/visual.xml"/>
  <option timestep="0.005" integrator="implicitfast"/>
  <include file="../common/blocks.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="6 6 0.1" pos="0 0 -0.75" material="floor_mat" group="0"/>
    <geom name="table" type="box" size="0.6 0.45 0.02" pos="0 0.45 -0.02" material="table_mat" contype="1" conaffinity="1" group="0"/>
    <camera name="overhead" pos="0 0.33 1.1" xyaxes="1 0 0 0 1 0" fovy="55"/>
    <body name="base" pos="0 0 0.054">
      <geom name="base_geom" type="cylinder" size="0.05 0.03" class="link"/>
      <body name="upper" gravcomp="1">
        <joint name="shoulder" type="hinge" axis="0 0 1" range="-180 180"/>
        <geom name="upper_link" class="link" fromto="0 0 0.03 0.24 0 0.03" size="0.015"/>
        <body name="fore" pos="0.24 0 0" gravcomp="1">
          <joint name="elbow" type="hinge" axis="0 0 1" range="-150 150"/>
          <geom name="fore_link" class="link" fromto="0 0 0.03 0.18 0 0.03" size="0.012"/>
          <body name="wrist" pos="0.18 0 0" gravcomp="1">
            <joint name="wrist" type="hinge" axis="0 0 1" range="-120 120"/>
            <geom name="hand_link" class="link" fromto="0 0 0.03 0.08 0 0.03" size="0.01"/>
            <body name="gripper" pos="0.08 0 0" gravcomp="1">
              <body name="finger_l" pos="0 0.02 0">
                <joint name="finger_l" type="slide" axis="0 1 0" range="-0.015 0"/>
                <geom name="finger_l_geom" class="link" type="box" size="0.004 0.003 0.02" pos="0 0 0.02"/>
              </body>
              <body name="finger_r" pos="0 -0.02 0">
                <joint name="finger_r" type="slide" axis="0 -1 0" range="-0.015 0"/>
                <geom name="finger_r_geom" class="link" type="box" size="0.004 0.003 0.02" pos="0 0 0.02"/>
              </body>
              <!-- touch sensing: a block within 6 mm of this marker is felt; it exerts no force -->
              <geom name="grip_tip" type="sphere" size="0.012" rgba="0.95 0.9 0.05 1" group="1"
                    contype="0" conaffinity="0" mass="0.01"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint joint1="finger_l" joint2="finger_r"/>
  </equality>
  <actuator>
    <position name="grip" joint="finger_l" kp="50" ctrlrange="-0.015 0"/>
  </actuator>
</mujoco>
