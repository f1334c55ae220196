<!-- Shared visual and physics defaults for pschema scenes: no shadows, no multisampling (CPU rendering). -->
<mujoco>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <headlight ambient="0.6 0.6 0.6" diffuse="0.4 0.4 0.4" specular="0 0 0"/>
    <global offwidth="640" offheight="480"/>
  </visual>
  <default>
    <default class="block">
      <geom type="box" size="0.02 0.02 0.02" mass="0.05" friction="1 0.01 0.001" contype="1" conaffinity="3" group="0"/>
    </default>
    <default class="link">
      <geom type="capsule" contype="0" conaffinity="0" rgba="0.55 0.55 0.6 1" group="2" mass="0.5"/>
    </default>
  </default>
  <asset>
    <material name="table_mat" rgba="0.62 0.6 0.55 1" specular="0"/>
    <material name="floor_mat" rgba="0.25 0.25 0.25 1" specular="0"/>
  </asset>
</mujoco>
