# planar3 (scenes/planar3: scene.xml + robot.yaml, no Python) through the iCub's progression with
# only the robot changed: initial learning, touch, grasp and stack (§5.2, §5.5, §5.13). planar3
# has no pointing plane and no stereo, so the iCub's pointing stage is left out and its `depth`
# sense hears nothing. Initial learning is the iCub's: 'drop' is spoken at each release, the
# scaffolding the stacking stage relies on (§5.13, Fig. 5.42); its bound is raised to the
# Adept's, 200 steps, since planar3 has 105 actions to try (the iCub 50).
id: planar3_stacking
description: "planar3: initial learning -> touch -> grasp -> stack (the iCub's stages)"
seed: 0
robot:
  scene: planar3
  perception: rendered
  objects: [blue, red, green]
stages:
  - include: stages/icub_initial_learning.yaml
    end: {max_steps: 200}
  - include: stages/icub_touch.yaml
  - include: stages/icub_grasp.yaml
  - include: stages/icub_stacking.yaml
