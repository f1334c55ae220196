# planar3 (scenes/planar3: scene.xml + robot.yaml, no Python) through the iCub's progression with
# only the robot changed: initial learning, touch, grasp and stack (§5.2, §5.5, §5.13). planar3
# has no pointing plane and no stereo, so the iCub's pointing stage is left out and its `depth`
# sense hears nothing.
id: planar3_stacking
description: "planar3: initial learning -> touch -> grasp -> stack (the iCub's stages)"
seed: 0
robot:
  scene: planar3
  perception: rendered
  objects: [blue, red, green]
stages:
  - include: stages/adept_initial_learning.yaml
  - include: stages/icub_touch.yaml
  - include: stages/icub_grasp.yaml
  - include: stages/icub_stacking.yaml
