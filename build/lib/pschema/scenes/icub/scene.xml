<!-- iCub scene (thesis §4.2.1, Fig. 5.4): the humanoid at a table with coloured blocks; the
     table extends beyond the arm's reach (extra-personal space). -->
<mujoco model="icub">
  <include file="../common/visual.xml"/>
  <option timestep="0.005" integrator="implicitfast"/>
  <include file="robot.xml"/>
  <include file="../common/blocks.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="6 6 0.1" pos="0 0 -0.75" material="floor_mat" group="0"/>
    <geom name="table" type="box" size="0.6 0.65 0.02" pos="0 0.65 -0.02" material="table_mat" contype="1" conaffinity="1" group="0"/>
  </worldbody>
</mujoco>
