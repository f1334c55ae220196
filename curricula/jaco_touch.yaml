# A Kinova Jaco (scenes/jaco: dm_control's MJCF arm + hand from the installed dm-control package,
# composed with our table, blocks and overhead camera) learns to touch with the Adept's stage
# fragments: initial learning of every joint configuration, then Exp. 1 (§5.2): an object moved
# through reachable places until a generalised touching schema.
id: jaco_touch
description: "Kinova Jaco (dm-control model): initial learning -> touch (the Adept's stages)"
seed: 0
robot:
  scene: jaco
  perception: rendered
  objects: [blue, red]
stages:
  - include: stages/adept_initial_learning.yaml
  - include: stages/adept_touch.yaml
