# The official iCub (scenes/icub_official: icub-models' URDF, its real arm, neck and torso
# kinematics, set at the table as a real iCub is) through the iCub's developmental progression
# from a 'new born' state to stacking (thesis §5.15, Table 5.4), the stages of
# curricula/icub_stacking.yaml with only the robot changed: eye, head and arm babbling (the
# sensorimotor maps, appendix A.3), initial learning (§5.1.2), touching (Exp. 1), pointing
# with depth (Exp. 2), grasping (Exp. 4) and stacking with the word 'drop' as scaffolding
# (Exp. 12, §5.13).
#
# Every stage after initial learning ends when learning in it has saturated (as
# icub_stacking.yaml); the babbling draws from the run seed (each seed its own body) and the
# caregiver puts each block at a continuous place drawn over the table (`at: random_place`).
# The arm stages babble longer than our iCub's: the real arm's joints range widely (shoulder
# roll 0-161 deg), so about three babbles in four put the hand out of the eyes' view, and the
# reach map grows for longer before it saturates (docs/BODY.md "icub_official").
#
# The babble stages' budgets (`max_steps`) are inputs: safety caps, not ends (§2.2: a stage
# ends when little novel input is found; the thesis sets no budget). Each is set by one stated
# rule, not fitted to a seed: twice the slowest saturation among seeds 0-19 measured with no
# cap in reach (max_steps 30000), rounded up to a thousand babbles (`bench/babble_saturation.py
# ... --rule`; docs/BODY.md "Babble budgets"). Seeds 0-19: eye 1458-3344, head 1089-1822, arm
# elbow constrained 1716-4537, elbow free 1915-5065 babbles -> budgets 7000, 4000, 10000, 11000.
id: icub_official_stacking
description: "official iCub (icub-models URDF): babbling -> initial learning -> touch -> point -> grasp -> stack"
seed: 0
robot:
  scene: icub_official
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
thesis: {table: table_5_4}
stages:
  # sensorimotor development (§4.2.2, appendix A.3): constraints lifted eye -> head -> arm
  - include: stages/icub_babble_eyes.yaml
    end: {max_steps: 7000}
  - include: stages/icub_babble_head.yaml
    end: {max_steps: 4000}
  - include: stages/icub_babble_arm.yaml
    end: {saturation: {map_growth: {window: 900}}, max_steps: 10000}
  - include: stages/icub_babble_arm_elbow.yaml
    end: {saturation: {map_growth: {window: 900}}, max_steps: 11000}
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
