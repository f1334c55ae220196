# Experiment 4 (§5.5), iCub: starting from touching (Exp. 1), an object is placed where none has
# been before. The touching schema is repeated (Fig. 5.11) until its excitation drops below the
# grasp schema's, excited by touch (Fig. 5.12); grasping while touching gives 'holding'
# (Fig. 5.13), and a second object elsewhere yields the generalised grasp (Fig. 5.14).
id: exp04_grasp
description: "Exp. 4: learning to grasp (iCub)"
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
