# planar3 (scenes/planar3: scene.xml + robot.yaml, no Python) learns to touch: the Adept's stage
# fragments with only the robot changed — initial learning of every joint configuration, then
# Exp. 1 (§5.2): an object moved through reachable places until a generalised touching schema.
id: planar3_touch
description: "planar3: initial learning -> touch (the Adept's stages, another robot)"
seed: 0
robot:
  scene: planar3
  perception: rendered
  objects: [blue, red]
stages:
  - include: stages/adept_initial_learning.yaml
  - include: stages/adept_touch.yaml
