# Experiment 5 (§5.6), iCub: goal mode. After touching, pointing and grasping have been learnt
# (Exp. 1, 2, 4), target world states are requested instead of letting excitation choose:
# scenario 1 (§5.6.1), an object out of reach in a place never used and the target 'touching
# object 3' (Fig. 5.16): the plan chains generalised pointing and touching (Fig. 5.18); the
# caregiver fetches the pointed-at object as in Exp. 2, then the robot touches it.
# Scenario 2 (§5.6.4), an object at an unseen reachable place and the target 'holding object 1'
# (Fig. 5.19): the plan chains generalised touching and grasping (Fig. 5.20).
id: exp05_target_states
description: "Exp. 5: achieving target states (iCub, goal mode)"
seed: 0
robot:
  scene: icub
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
stages:
  - include: ../stages/icub_initial_learning.yaml
  - include: ../stages/icub_touch.yaml
  - include: ../stages/icub_point.yaml
  - include: ../stages/icub_grasp.yaml
  - name: pointing target
    mode: goal
    constraints:
      senses: [vision, touch, depth, proprioception]
      objects: [green]
    caregiver:
      - when: {stage_start: true}
        # §5.6.3: the plan holds "were the object to be placed in some unknown out of reach
        # location in which an object had never previously been encountered"
        do: {place: {object: green, at: random_unused, region: unreachable}}
      - when: {robot_points_at_unreachable: true}
        do: {fetch: {to: random_unused, region: reachable}}
    goals:
      - [{type: touch, props: {id: 3}}]
    end: {max_steps: 10}
  - name: grasping target
    mode: goal
    constraints:
      senses: [vision, touch, depth, proprioception]
      objects: [blue]
    caregiver:
      - when: {stage_start: true}
        # §5.6.4: "We place an object at a previously unseen location on the table"
        do: {place: {object: blue, at: random_unused, region: reachable}}
    goals:
      - [{type: holding, props: {id: 1}}]
    end: {max_steps: 10}
