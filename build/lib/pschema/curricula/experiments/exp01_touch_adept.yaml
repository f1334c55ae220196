# Experiment 1 (§5.2), Adept: initial learning of the 111 joint configurations, then an object
# moved through two or three reachable places until the generalised touching schema
# 'object $a in field $x -> target finger in field $x -> touching' (Fig. 5.3) is formed.
id: exp01_touch_adept
description: "Exp. 1: learning to touch (Adept)"
seed: 0
robot:
  scene: adept
  perception: rendered
  objects: [blue, red]
thesis: {table: table_5_3}
stages:
  - include: ../stages/adept_initial_learning.yaml
  - include: ../stages/adept_touch.yaml
