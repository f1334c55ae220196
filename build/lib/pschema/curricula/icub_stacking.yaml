# The iCub's developmental progression from a 'new born' state to stacking (thesis §5.15,
# Table 5.4): initial learning (§5.1.2), touching (Exp. 1), pointing with depth (Exp. 2),
# grasping (Exp. 4) and stacking with the word 'drop' as scaffolding (Exp. 12, §5.13).
id: icub_stacking
description: "iCub: initial learning -> touch -> point -> grasp -> stack (Table 5.4)"
seed: 0
robot:
  scene: icub
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
thesis: {table: table_5_4}
stages:
  - include: stages/initial_learning.yaml
    constraints:
      senses: [vision, touch, audio, proprioception]
      objects: []
      words: [drop]
    caregiver:
      # §5.13: "when the robot randomly selected a releasing action the word 'drop' was spoken"
      - when: {after_action: {kind: release}}
        do: {say: {words: drop}}
    end: {all_actions_tried: true, max_steps: 100}

  - name: learning to touch
    constraints:
      senses: [vision, touch, depth, proprioception]
      objects: [blue, red]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      # Exp. 1: "we place new objects in different positions"
      - when: {after_action: {schema: touching, new_schema: true}}
        do: {remove: {object: blue}}
        times: 1
      - when: {after_action: {schema: touching, new_schema: true}}
        do: {place: {object: red, at: random_unused, region: reachable}}
        times: 1
    end:
      condition: {generalised_schema: {action: target, count: 1}}
      max_steps: 30

  - name: learning to point
    constraints:
      senses: [vision, touch, depth, proprioception]
      objects: [green, red]
    caregiver:
      # two distant objects in two directions (§5.3.2: "a few additional examples with
      # different objects in different locations")
      - when: {stage_start: true}
        do: {place: {object: green, at: far-15}}
      # §5.3: the caregiver fetches what the robot points at, to the same place each time
      - when: {robot_points_at_unreachable: true}
        do: {fetch: {to: near-10}}
      - when: {after_action: {schema: pointing}}
        do: {remove: {object: green}}
        times: 1
      - when: {after_action: {schema: pointing}}
        do: {place: {object: red, at: far-23}}
        times: 1
    end:
      condition: {generalised_schema: {action: target, count: 1}}
      max_steps: 30

  - name: learning to grasp
    constraints:
      senses: [vision, touch, depth, proprioception]
      objects: [blue, green]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      - when: {after_action: {schema: grasping, new_schema: true}}
        do: {remove: {object: blue}}
        times: 1
      - when: {after_action: {schema: grasping, new_schema: true}}
        do: {place: {object: green, at: random_unused, region: reachable}}
        times: 1
    end:
      condition: {generalised_schema: {action: grasp, count: 1}}
      max_steps: 40

  - name: stacking objects
    constraints:
      senses: [vision, touch, audio, depth, proprioception]
      objects: [blue, red]
      words: [drop]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      - when: {after_action: {schema: grasping}}
        do: {place: {object: red, at: random_unused, region: reachable}}
        times: 1
      # §5.13: "When the robot holds the first object over the second we say the word 'drop'"
      - when: {holds_above: {held: blue, over: red}}
        do: {say: {words: drop}}
        times: 1
    end:
      condition: {observed: {type: stacked}}
      max_steps: 40
