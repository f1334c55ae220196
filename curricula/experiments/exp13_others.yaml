# Experiment 13 (§5.14): interpreting others' actions. A memory developed on the iCub (touch,
# grasp, and a goal run in which reach-to-touch then grasp achieved 'holding', so that chain is
# remembered as useful) is shown an object, then another agent's hand touching it (observe
# mode). The memory explains the act with its own generalised touching schema (Fig. 5.46) and
# predicts the rest of the useful chain, grasping, as the other's goal (Fig. 5.47).
id: exp13_others
description: "Exp. 13: interpreting others' actions (iCub memory, fed stimuli)"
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
  - name: holding an object
    mode: goal
    constraints:
      senses: [vision, touch, depth, proprioception]
      objects: [green]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: green, at: random_unused, region: reachable}}
    goals:
      - [{type: holding, props: {id: 3}}]
    end: {max_steps: 10}
  - name: watching another agent
    mode: observe
    constraints:
      senses: [vision, touch, depth]
      objects: [red]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: red, at: random_unused, region: reachable}}
      # first the object alone, then the other agent's hand touching it
      - when: {step: 1}
        do: {other_agent: {touch: red}}
    end: {max_steps: 2}
