<!-- Adept scene (thesis §4.1.1, Fig. 4.2): arm, table extending beyond the envelope, overhead camera
     above the arm looking out over the work area (§4.1.3) so the raised finger projects onto
     distant table positions. -->
<mujoco model="adept">
  <include file="../common/visual.xml"/>
  <option timestep="0.005" integrator="implicitfast"/>
  <include file="robot.xml"/>
  <include file="../common/blocks.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="6 6 0.1" pos="0 0 -0.75" material="floor_mat" group="0"/>
    <geom name="table" type="box" size="0.9 0.7 0.02" pos="0 0.7 -0.02" material="table_mat" contype="1" conaffinity="1" group="0"/>
    <camera name="overhead" pos="0 -0.05 0.8" xyaxes="1 0 0 0 0.81915 0.57358" fovy="60"/>
  </worldbody>
</mujoco>
