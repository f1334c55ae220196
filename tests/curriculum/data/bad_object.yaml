id: bad_object
robot:
  scene: icub
  objects: [blue, red]
stages:
  - name: one
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: bleu, region: reachable}}
