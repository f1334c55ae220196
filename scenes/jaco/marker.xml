<!-- Added between the Jaco's fingers (robot.yaml model.add): pschema perceives its effector as a
     yellow blob and grasps virtually (§4.2.1, §5.1.2); the dm_control hand has no such marker. -->
<mujoco>
  <worldbody>
    <body name="grip_marker">
      <geom name="grip_tip" type="sphere" size="0.012" rgba="0.95 0.9 0.05 1" group="1"
            contype="0" conaffinity="0" mass="0.01"/>
    </body>
  </worldbody>
</mujoco>
