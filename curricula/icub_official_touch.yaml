# The official iCub (scenes/icub_official: icub-models' URDF, its real arm kinematics) develops
# from a 'new born' state to touching (thesis §5.15, Table 5.4's first stages): eye, head and
# arm babbling on its own arm (constraints lifted eye -> head -> arm, appendix A.3), initial
# learning (§5.1.2), touching (Exp. 1).
id: icub_official_touch
description: "official iCub (icub-models URDF): babbling -> initial learning -> touch"
seed: 0
robot:
  scene: icub_official
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
stages:
  - include: stages/icub_babble_eyes.yaml
  - include: stages/icub_babble_head.yaml
  - include: stages/icub_babble_arm.yaml
  - include: stages/icub_babble_arm_elbow.yaml
  - include: stages/icub_initial_learning.yaml
  - include: stages/icub_touch.yaml
