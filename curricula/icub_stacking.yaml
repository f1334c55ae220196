# The iCub's developmental progression from a 'new born' state to stacking (thesis §5.15,
# Table 5.4): eye, head and arm babbling (the sensorimotor maps), initial learning (§5.1.2), touching (Exp. 1), pointing with depth (Exp. 2),
# grasping (Exp. 4) and stacking with the word 'drop' as scaffolding (Exp. 12, §5.13).
# Every place is drawn among those not used before (the stage fragments say why).
id: icub_stacking
description: "iCub: initial learning -> touch -> point -> grasp -> stack (Table 5.4)"
seed: 0
robot:
  scene: icub
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
thesis: {table: table_5_4}
stages:
  # sensorimotor development (§4.2.2, appendix A.3): constraints lifted eye -> head -> arm
  - include: stages/icub_babble_eyes.yaml
  - include: stages/icub_babble_head.yaml
  - include: stages/icub_babble_arm.yaml
  - include: stages/icub_babble_arm_elbow.yaml
  - include: stages/icub_initial_learning.yaml
  - include: stages/icub_touch.yaml
  - include: stages/icub_point.yaml
  - include: stages/icub_grasp.yaml
  - include: stages/icub_stacking.yaml
