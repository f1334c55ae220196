# Experiment 12 (§5.13), iCub: stacking objects with linguistic scaffolding. From touching
# (Exp. 1) and grasping (Exp. 4), with 'drop' spoken at each release during initial learning
# (Fig. 5.42), the robot grasps a first object, reaches (holding it) to a second one, hears
# 'drop' when holding it above, releases and learns a schema predicting 'stacked' (Fig. 5.44).
id: exp12_stacking
description: "Exp. 12: stacking objects with linguistic scaffolding (iCub)"
seed: 0
robot:
  scene: icub
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
stages:
  - include: ../stages/icub_initial_learning.yaml
  - include: ../stages/icub_touch.yaml
  - include: ../stages/icub_grasp.yaml
  - include: ../stages/icub_stacking.yaml
