# A Kinova Jaco (scenes/jaco: dm_control's MJCF from the installed dm-control package) through
# the iCub's progression with only the robot changed, as planar3_stacking: initial learning,
# touch, grasp and stack (§5.2, §5.5, §5.13). The Jaco here has no pointing plane and no stereo,
# so the iCub's pointing stage is left out. Initial learning is the iCub's: 'drop' is spoken at
# each release, the scaffolding the stacking stage relies on (§5.13, Fig. 5.42).
id: jaco_stacking
description: "Kinova Jaco (dm-control model): initial learning -> touch -> grasp -> stack (the iCub's stages)"
seed: 0
robot:
  scene: jaco
  perception: rendered
  objects: [blue, red, green]
stages:
  - include: stages/icub_initial_learning.yaml
    end: {max_steps: 200}
  - include: stages/icub_touch.yaml
  - include: stages/icub_grasp.yaml
  - include: stages/icub_stacking.yaml
