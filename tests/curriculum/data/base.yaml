id: base
robot:
  scene: icub
  objects: [blue, red]
stages:
  - include: fragment.yaml
    name: warm up
    end: {max_steps: 30}
  - name: learning to touch
    constraints:
      objects: [blue]
      words: [touch]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      - when: {robot_touches: blue}
        do: {say: {words: touch}}
    end:
      saturation: {no_new_schema_for: 10}
      max_steps: 200
