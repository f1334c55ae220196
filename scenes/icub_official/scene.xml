<!-- The official iCub (icub-models' iCubGazeboV2_7 URDF, CC-BY-SA-4.0, not in this repository:
     robot.yaml `model:` finds it in the installed package and mounts it at `robot_mount`) at
     the iCub's table with coloured blocks (thesis §4.2.1, Fig. 5.4). -->
<mujoco model="icub_official">
  <include file="../common/visual.xml"/>
  <option timestep="0.005" integrator="implicitfast"/>
  <include file="../common/blocks.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="6 6 0.1" pos="0 0 -0.75" material="floor_mat" group="0"/>
    <geom name="table" type="box" size="0.6 0.65 0.02" pos="0 0.65 -0.02" material="table_mat" contype="1" conaffinity="1" group="0"/>
    <!-- behind the table's near edge, at its height: the robot's root goes here (robot.yaml mount) -->
    <site name="robot_mount" pos="0 0 0"/>
  </worldbody>
</mujoco>
