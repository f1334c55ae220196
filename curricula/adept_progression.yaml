# The Adept arm's developmental progression from a 'new born' state to pointing (thesis
# §5.15, Table 5.3): motor babbling with vision constrained, then vision mapping (initial learning of 111 joint configurations, §5.1.1), touching (Exp. 1)
# and pointing, learnt field by field as counter-examples to touching (Exp. 2, §5.3.1).
id: adept_progression
description: "Adept: initial learning -> touch -> point (Table 5.3)"
seed: 0
robot:
  scene: adept
  perception: rendered
  objects: [blue, red]
thesis: {table: table_5_3}
stages:
  # motor babbling with vision constrained, then vision mapped onto the babbled schemas
  # (§2.3.1, the 2011 paper's Fig. 3): together the thesis's initial learning
  - include: stages/adept_motor_babbling.yaml
  - include: stages/adept_vision_mapping.yaml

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
        times: 2
    # LCAS (§2.2): the stage ends when learning in it has saturated, not on the schema Table
    # 5.3 counts; the Adept keeps its surveyed spots (one per visual field: it has no gaze to
    # reach along, docs/REPRODUCTION.md)
    end:
      saturation: {window: 20}
      max_steps: 80

  - name: learning to point
    constraints:
      senses: [vision, touch, proprioception]
      objects: [blue]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: unreachable}}
      # §5.3: a parent fetches the distant object the child reaches towards...
      - when: {robot_points_at_unreachable: true}
        do: {fetch: {to: random, region: reachable}}
      # ...and the experimenter offers it at the next far field, between actions
      - when: {after_action: {schema: pointing}}
        do: {move: {object: blue, at: random_unused, region: unreachable}}
    end:
      caregiver_exhausted: true   # every far field has been offered
      max_steps: 60
