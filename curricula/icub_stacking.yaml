# The iCub's developmental progression from a 'new born' state to stacking (thesis §5.15,
# Table 5.4): eye, head and arm babbling (the sensorimotor maps), initial learning (§5.1.2), touching (Exp. 1), pointing with depth (Exp. 2),
# grasping (Exp. 4) and stacking with the word 'drop' as scaffolding (Exp. 12, §5.13).
#
# As LCAS says (§2.2), every stage after initial learning ends when learning in it has
# saturated — no schema created or generalised for `window` steps — or on its budget, never on
# the schema Table 5.4 counts (the fragments' `condition:` ends, which the experiments keep,
# are switched off here). The babbling draws from the run seed, so each seed has its own body
# (pschema/run/babble.py), and the caregiver puts each block at a continuous place drawn over
# the table (`at: random_place`, a gaze cell not used before), not at a surveyed reach spot.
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
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_place, region: reachable}}
      - when: {after_action: {schema: touching, new_schema: true}}
        do: {remove: {object: blue}}
        times: 1
      - when: {after_action: {schema: touching, new_schema: true}}
        do: {place: {object: red, at: random_place, region: reachable}}
        times: 1
    end: {condition: null, saturation: {window: 20}, max_steps: 40}
  - include: stages/icub_point.yaml
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: green, at: random_place, region: unreachable}}
      - when: {robot_points_at_unreachable: true}
        do: {fetch: {to: random_place, region: reachable, same_place: true}}
      - when: {after_action: {schema: pointing}}
        do: {remove: {object: green}}
        times: 1
      - when: {after_action: {schema: pointing}}
        do: {place: {object: red, at: random_place, region: unreachable}}
        times: 1
    end: {condition: null, saturation: {window: 20}, max_steps: 40}
  - include: stages/icub_grasp.yaml
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_place, region: reachable}}
      - when: {after_action: {schema: grasping, new_schema: true}}
        do: {remove: {object: blue}}
        times: 1
      - when: {after_action: {schema: grasping, new_schema: true}}
        do: {place: {object: green, at: random_place, region: reachable}}
        times: 1
    end: {condition: null, saturation: {window: 20}, max_steps: 60}
  - include: stages/icub_stacking.yaml
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_place, region: reachable}}
      - when: {after_action: {schema: grasping}}
        do: {place: {object: red, at: random_place, region: reachable}}
        times: 1
      - when: {holds_above: {held: blue, over: red}}
        do: {say: {words: drop}}
        times: 1
    end: {condition: null, saturation: {window: 20}, max_steps: 60}
