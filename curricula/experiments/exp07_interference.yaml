# Experiment 7 (§5.8), iCub: coping with interference. With touching and grasping learnt
# (Exp. 1, 4) the target is 'holding object 3' (Fig. 5.26) with the object in front of the
# robot. The plan is touch -> grasp (Fig. 5.27). As the robot reaches, the caregiver moves the
# object to a second place; the grasp's pre-condition 'touching object 3' no longer holds, so
# the robot re-plans from the real state: reach to the new place, then grasp (Fig. 5.28).
id: exp07_interference
description: "Exp. 7: coping with interference from other agents (iCub, goal mode)"
seed: 0
robot:
  scene: icub
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
stages:
  - include: ../stages/icub_initial_learning.yaml
  - include: ../stages/icub_touch.yaml
  - include: ../stages/icub_grasp.yaml
  - name: holding despite interference
    mode: goal
    constraints:
      senses: [vision, touch, depth, proprioception]
      objects: [green]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: green, at: random_unused, region: reachable}}
      # armed before the first reach, carried out half-way through it (position (2), Fig. 5.29)
      - when: {stage_start: true}
        do: {interfere: {object: green, at: random_unused, region: reachable}}
      # the caregiver asks for the target state (Fig. 5.26)
      - when: {stage_start: true}
        do: {request_goal: [{type: holding, props: {id: 3}}]}
    end: {max_steps: 10}
