# Experiment 2 (§5.3.1), Adept: from the developed touching state, an object is offered in each
# far field. The generalised touching schema is excited (Fig. 5.5); the robot reaches (points),
# the caregiver fetches the object into reach, and a specific pointing schema is made for the
# field (Fig. 5.6): a counter-example to touching. No generalised pointing schema can form.
id: exp02_point
description: "Exp. 2: learning to point (Adept)"
seed: 0
robot:
  scene: adept
  perception: rendered
  objects: [blue, red]
thesis: {table: table_5_3}
stages:
  - include: ../stages/adept_initial_learning.yaml
  - include: ../stages/adept_touch.yaml
  - include: ../stages/adept_point.yaml
