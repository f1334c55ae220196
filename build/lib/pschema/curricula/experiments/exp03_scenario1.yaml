# Exp. 3 scenario 1 (thesis §5.4.1): staged learning with generalisation on the Adept. Initial
# learning of the arm's movements with no object (§5.1.1), then a blue block is introduced and
# moved to further reachable fields after each touch until a generalised touching schema
# exists, then offered in the far fields, where reaching becomes pointing (§5.3.1).
# Same stages as curricula/adept_progression.yaml; reported in Tables 5.1 and 5.2.
id: exp03_scenario1
description: "Exp. 3 scenario 1: staged learning with generalisation (Tables 5.1/5.2)"
seed: 0
robot:
  scene: adept
  perception: rendered
  objects: [blue]
thesis: {table: table_5_1}
stages:
  - include: ../stages/initial_learning.yaml
    constraints:
      senses: [vision, touch, proprioception]
      objects: []
    end: {all_actions_tried: true, max_steps: 200}

  - name: learning to touch
    constraints:
      senses: [vision, touch, proprioception]
      objects: [blue]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      # §5.4.1: "the object will then be moved into two or three further positions"
      - when: {after_action: {schema: touching}}
        do: {move: {object: blue, at: random_unused, region: reachable}}
    end:
      condition: {generalised_schema: {action: target, count: 1}}
      max_steps: 30

  - name: learning to point
    constraints:
      senses: [vision, touch, proprioception]
      objects: [blue]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: unreachable}}
      - when: {robot_points_at_unreachable: true}
        do: {fetch: {to: random, region: reachable}}
      - when: {after_action: {schema: pointing}}
        do: {move: {object: blue, at: random_unused, region: unreachable}}
    end:
      caregiver_exhausted: true   # every far field has been offered
      max_steps: 60
