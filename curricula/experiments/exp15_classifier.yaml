# Experiment 15 (§6.2.5, issue 26, docs/OBSERVING.md): a classifier trained on frames the schema
# memory tagged. An iCub memory developed as in Exp. 13 (touch, grasp, a goal run reaching then
# grasping) watches the caregiver's visible arm touch and grasp red and blue blocks at new
# places; it interprets each act with its own schemas (§3.8) and its eye's frames are kept,
# tagged with the interpreting schema. Then, in held-out contexts — other places, other objects
# (green, and orange, which it has never seen), and without sensing what the hand does to the
# block (the act's end conditions unknown, §6.2.5) — the classifier trained on those frames
# recognises the act and feeds it back to the memory. Last, the robot does what it saw done.
id: exp15_classifier
description: "Exp. 15: recognising others' acts through a classifier trained on schema-tagged frames (§6.2.5)"
seed: 0
robot:
  scene: icub
  perception: rendered
  params: {depth: true, forget_after: 0.0, objects: [blue, red, green, orange]}
  objects: [blue, red, green, orange]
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
  - name: watching the caregiver
    mode: observe
    constraints:
      senses: [vision, touch, depth]
      objects: [red, blue]
    caregiver:
      # each step the caregiver puts a block at a place not used before and touches or grasps it
      - when: {every: 1}
        do: {other_agent: {act: [touch, grasp], object: [red, blue], at: random_unused,
                           region: reachable}}
    end: {max_steps: 8}
  - name: held-out contexts
    mode: observe
    constraints:
      senses: [vision, touch, depth]
      objects: [green, orange]
    caregiver:
      # other places, other objects, and what the hand does to the block is not sensed: only
      # the eyes see the act, so the memory alone cannot know its outcome (§6.2.5)
      - when: {every: 1}
        do: {other_agent: {act: [touch, grasp], object: [green, orange], at: random_unused,
                           region: reachable, felt: false, classify: true}}
    end: {max_steps: 6}
  - name: doing what it saw
    mode: goal
    constraints:
      senses: [vision, touch, depth, proprioception]
      objects: [orange]
    caregiver:
      # the caregiver grasps the orange block, unfelt; the robot recognises the grasp through
      # the classifier and sets itself its outcome (holding orange) as its goal
      - when: {stage_start: true}
        do: {other_agent: {act: grasp, object: orange, at: random, region: reachable,
                           felt: false, classify: true, imitate: true}}
    end: {max_steps: 10}
