<!-- Added to the official iCub's `r_hand` (robot.yaml model.add): the URDF's hand has no
     fingers; pschema's virtual grasp (§4.2.1, §5.1.2) and perception need a yellow hand marker. -->
<mujoco>
  <worldbody>
    <body name="hand_marker">
      <geom name="hand_geom" type="sphere" size="0.012" rgba="0.95 0.9 0.05 1" group="1"
            contype="0" conaffinity="0" mass="0.05"/>
    </body>
  </worldbody>
</mujoco>
