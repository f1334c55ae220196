# Experiment 2 (§5.3.2), iCub with depth: touching is (re)learnt with the reachability estimate
# (Fig. 5.7). An object out of reach does not excite touching; a plain reach to its gaze
# position does (Fig. 5.8), the caregiver fetches the object to the same place each time
# (Fig. 5.9), and after two far objects a generalised pointing schema forms (Fig. 5.10):
# 'unreachable obj $a at $x,$y -> target hand at $x,$y -> reachable obj $a at <fetch place>'.
id: exp02_point_icub
description: "Exp. 2: learning to point (iCub, depth)"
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
  - include: ../stages/icub_point.yaml
