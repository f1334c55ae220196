id: bad_trigger
robot:
  scene: icub
  objects: [blue]
stages:
  - name: one
    caregiver:
      - when: {after_acton: {schema: touching}}
        do: {remove: {object: blue}}
