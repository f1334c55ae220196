# Experiment 5, scenario 1 (§5.6.1-5.6.2), Adept: after touching and pointing (Exp. 1, 2; each
# far field learnt as a specific pointing schema), the object is put in one of the far fields
# learnt and the target 'touching' (Fig. 5.16) is requested. The plan chains that field's
# specific pointing schema with the generalised touching schema (Fig. 5.17); the caregiver
# fetches the object, and the robot touches it where it now is.
id: exp05_target_states_adept
description: "Exp. 5: achieving target states, pointing (Adept, goal mode)"
seed: 0
robot:
  scene: adept
  perception: rendered
  objects: [blue, red]
thesis: {table: table_5_3}
stages:
  - include: ../stages/adept_initial_learning.yaml
  - include: ../stages/adept_touch.yaml
  - include: ../stages/adept_point.yaml
  - name: pointing target
    mode: goal
    constraints:
      senses: [vision, touch, proprioception]
      objects: [blue]
    caregiver:
      - when: {stage_start: true}
        # §5.6.2: "One of these previously learned positions is chosen as the starting point"
        do: {place: {object: blue, at: random_used, region: unreachable}}
      - when: {robot_points_at_unreachable: true}
        do: {fetch: {to: random, region: reachable}}
    goals:
      - [{type: touch}]
    end: {max_steps: 10}
