# Exp. 3 scenario 2 (thesis §5.4.2): staged learning without generalisation. As scenario 1,
# but the agent cannot generalise, so to represent touching anywhere the block must be placed
# in every visually distinct reachable field: it is moved on to a reachable field it has not
# been in until none is left; then the far fields are offered as in scenario 1.
id: exp03_scenario2
description: "Exp. 3 scenario 2: staged learning without generalisation (Tables 5.1/5.2)"
seed: 0
robot:
  scene: adept
  perception: rendered
  objects: [blue]
agent:
  generalisation: false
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
      # without a generalised touching schema the robot does not seek the block out, so the
      # experimenter moves it on whenever an action taught the robot nothing new
      - when: {after_action: {schema: any, new_schema: false}}
        do: {move: {object: blue, at: random_unused, region: reachable}}
    end:
      caregiver_exhausted: true   # the block has been in every reachable field
      max_steps: 2000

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
      caregiver_exhausted: true
      max_steps: 200
