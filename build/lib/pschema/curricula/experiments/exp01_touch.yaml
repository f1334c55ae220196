# Experiment 1 (§5.2), iCub: from initial learning only, an object is introduced; the robot is
# reminded of seeing its hand where the object is (Fig. 5.1), reaches, feels an unexpected
# touch (Fig. 5.2); objects in new places lead to the generalised touching schema (Fig. 5.3).
id: exp01_touch
description: "Exp. 1: learning to touch (iCub)"
seed: 0
robot:
  scene: icub
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
thesis: {table: table_5_4}
stages:
  - include: ../stages/icub_initial_learning.yaml
  - include: ../stages/icub_touch.yaml
