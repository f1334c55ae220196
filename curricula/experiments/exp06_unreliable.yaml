# Experiment 6 (§5.7), iCub: reasoning from unreliable information. The generalised pointing
# schema (Fig. 5.21) predicts the fetched object arrives where it was usually put during Exp. 2.
# The target is 'holding object 3' with the object out of reach (Fig. 5.22): the plan chains
# pointing, touching and grasping (Fig. 5.23). The caregiver defies the prediction and fetches
# the object to a reachable place where it has never been; the touching and grasping schemas
# are instantiated from the real state just before each runs (Fig. 5.25).
id: exp06_unreliable
description: "Exp. 6: reasoning from unreliable information (iCub, goal mode)"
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
  - name: holding a distant object
    mode: goal
    constraints:
      senses: [vision, touch, depth, proprioception]
      objects: [green]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: green, at: random_unused, region: unreachable}}
      # §5.7: a reachable place where it has never been, not where the pointing schema expects it
      - when: {robot_points_at_unreachable: true}
        do: {fetch: {to: random_unused, region: reachable}}
    goals:
      - [{type: holding, props: {id: 3}}]
    end: {max_steps: 10}
