<!-- A Kinova Jaco arm and hand (dm_control's third_party/kinova MJCF, not in this repository:
     robot.yaml `model:` finds it in the installed dm-control package and mounts it at
     `robot_mount`) at a table with coloured blocks and an overhead camera (as the Adept's, §4.1). -->
<mujoco model="jaco">
  <include file="../common/visual.xml"/>
  <option timestep="0.005" integrator="implicitfast"/>
  <include file="../common/blocks.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="6 6 0.1" pos="0 0 -0.75" material="floor_mat" group="0"/>
    <geom name="table" type="box" size="0.6 0.45 0.02" pos="0 0.45 -0.02" material="table_mat" contype="1" conaffinity="1" group="0"/>
    <site name="robot_mount" pos="0 0 0"/>
    <!-- overhead, behind the arm, looking out over the table -->
    <camera name="overhead" pos="0 -0.25 1.3" xyaxes="1 0 0 0 0.8 0.6" fovy="60"/>
  </worldbody>
</mujoco>
