# Exp. 3 scenario 3 (thesis §5.4.3): learning without stages, with generalisation. The robot
# never gets to learn the effects of its arm movements without an object: the blue block is
# on the table from the first action while the robot babbles, and the experimenter moves it to
# a new reachable field after every babbling round (one step per joint configuration of the
# arm, 111 on the Adept: a round in which each movement could be tried with the block there),
# until the block has been in every reachable field.
# Every action is first experienced with an object present, so the object's field becomes a
# pre-condition of every schema (§5.4.4) - hence thousands of actions and schemas.
id: exp03_scenario3
description: "Exp. 3 scenario 3: no stages, generalisation on (Tables 5.1/5.2)"
seed: 0
robot:
  scene: adept
  perception: rendered
  # the block is on the table - and seen - from the very first action, before the finger has
  # mapped the visual fields: a field is made where it is seen (docs/BODY.md)
  params: {object_fields: true}
  objects: [blue]
thesis: {table: table_5_1}
stages:
  - name: learning without stages
    constraints:
      senses: [vision, touch, proprioception]
      objects: [blue]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      - when: {every: 111}
        do: {move: {object: blue, at: random_unused, region: reachable}}
    end:
      caregiver_exhausted: true   # the block has been in every reachable field
      max_steps: 20000
