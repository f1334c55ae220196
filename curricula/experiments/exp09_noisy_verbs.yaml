# Experiment 9 (§5.10), iCub: learning verbs in a noisy environment. As in Exp. 8 a verb is
# spoken with each act, but often inside a sentence: 'this is touch' while touching, 'this is
# grasp' while grasping, 'this is drop' while releasing. 'touch' is only ever heard with touching,
# 'this' and 'is' with everything, so the co-occurrence ratios make the action word contribute
# more excitation to its schema than the general words do (Fig. 5.31, 5.32). A last stage
# says the three sentences before the decisions they should sway and logs each word's share.
id: exp09_noisy_verbs
description: "Exp. 9: learning verbs in a noisy environment (iCub)"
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
  - name: noisy verbs
    mode: play
    constraints:
      senses: [vision, touch, audio, depth, proprioception]
      objects: [red]
      words: [this, is, touch, grasp, drop]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: red, at: random_unused, region: reachable}}
      - when: {after_action: {schema: touching}}
        do: {say: {words: touch, noise: {words: [this, is], probability: 0.75}}}
      - when: {after_action: {schema: grasping}}
        do: {say: {words: grasp, noise: {words: [this, is], probability: 0.75}}}
      # §5.10: "similar sentences are then also used in other contexts, such as ... 'this is
      # drop'": a reaction to the robot holding the object (not a clock), heard before its
      # next decision; the robot releases, hearing it (as 'this is drop' in the last stage)
      - when: {after_action: {schema: grasping}}
        do: {say: {words: drop, noise: {words: [this, is], probability: 0.75}, timing: between}}
      # a released object falls where it is; put it somewhere new to play with again
      - when: {after_action: {kind: release}}
        do: {move: {object: red, at: random_unused, region: reachable}}
    end: {max_steps: 40}
  # Fig. 5.31: with a new object, each sentence is heard just before the decision it should
  # sway, as a reaction to the robot's state: the object put on the table ('this is touch'),
  # the robot touching it ('this is grasp'), the robot holding it ('this is drop'). The
  # contribution of every word to the selected schema is logged (`pschema replay --plot words`)
  - name: hearing the sentences
    mode: play
    constraints:
      senses: [vision, touch, audio, depth, proprioception]
      objects: [red]
      words: [this, is, touch, grasp, drop]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: red, at: random_unused, region: reachable}}
      - when: {stage_start: true}
        do: {say: {words: this is touch}}
      - when: {robot_touches: red}
        do: {say: {words: this is grasp, timing: between}}
        times: 1
      - when: {after_action: {schema: grasping}}
        do: {say: {words: this is drop, timing: between}}
        times: 1
    end: {max_steps: 8}
