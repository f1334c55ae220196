# Experiment 11 (§5.12): responding to simple sentences. Building on Exp. 8 (the verb 'touch',
# learnt here on the iCub) and Exp. 10 (the names 'red' and 'green'), a red and a green object
# are on the table at once, so the generalised touching schema has two instantiations
# (Fig. 5.37). Once the robot has played itself bored, the caregiver says 'touch red', then
# 'touch green', then 'touch' and 'red' alone (Fig. 5.38-5.41): a verb-noun pair makes the
# instantiation on the named object the most excited and it is executed.
id: exp11_sentences
description: "Exp. 11: responding to simple sentences (iCub)"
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
  - include: ../stages/icub_verb_touch.yaml
  - include: ../stages/icub_name_red.yaml
  - include: ../stages/icub_name_green.yaml
  - name: sentences
    mode: play
    constraints:
      senses: [vision, touch, audio, depth, proprioception]
      objects: [red, green]
      words: [touch, red, green]
      actions: [reach, target]   # no grasping here: a held object would follow the hand
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: red, at: random_unused, region: reachable}}
      - when: {stage_start: true}
        do: {place: {object: green, at: random_unused, region: reachable}}
      - when: {step: 9}
        do: {say: {words: touch red}}
      - when: {step: 11}
        do: {say: {words: touch green}}
      - when: {step: 13}
        do: {say: {words: touch}}
      - when: {step: 15}
        do: {say: {words: red}}
    end: {max_steps: 17}
