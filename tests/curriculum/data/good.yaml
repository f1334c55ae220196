id: tiny_touch
description: "Initial learning, then touching a blue block."
seed: 3
robot:
  scene: icub
  perception: state
  params: {depth: false}
  objects: [blue, red]
agent:
  generalisation: true
thesis:
  table: table_5_4
stages:
  - include: ../../../curricula/stages/initial_learning.yaml
    end: {max_steps: 40}
  - name: learning to touch
    constraints:
      senses: [vision, touch]
      actions: [reach, press]
      objects: [blue]
      words: [touch, this, is]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      - when: {after_action: {schema: touching, new_schema: true}}
        do: {move: {object: blue, at: {weighted: {near-1: 2, near-2: 1}}, region: reachable}}
        times: 2
      - when: {every: 10}
        do: {say: {words: "this is touch"}}
    end:
      saturation: {no_new_schema_for: 10}
      condition: {generalised_schema: {action: "target", count: 1}}
      max_steps: 60
    thesis_row: {schemas: 52, generalised: 1, actions: 57}
