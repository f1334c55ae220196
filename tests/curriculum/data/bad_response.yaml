id: bad_response
robot:
  scene: icub
  objects: [blue]
stages:
  - name: one
    caregiver:
      - when: {every: 5}
        do:
          plcae: {object: blue}
