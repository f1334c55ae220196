# Experiment 11 (§5.12): responding to simple sentences. Building on Exp. 8 (the verb 'touch',
# learnt here on the iCub) and Exp. 10 (the names 'red' and 'green'), a red and a green object
# are on the table at once, so the generalised touching schema has two instantiations
# (Fig. 5.37). The caregiver says 'touch', 'red', 'touch red' and 'touch green'
# (Fig. 5.38-5.41): a verb-noun pair makes the instantiation of the touching schema on the
# named object the most excited and it is executed; 'touch' alone touches either object;
# 'red' alone excites a red instantiation (of grasping, in the thesis).
# The whole repertoire is available (grasping included, as in the thesis). Each utterance has
# its own stage, as the thesis records each figure "upon hearing" it: both objects are put on
# the table at new places, the caregiver says the utterance, and the robot's first decision is
# the response (Fig. 5.38-5.41 are that decision's excitations; `pschema replay --plot words`).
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
  - name: "hearing 'touch'"
    mode: play
    constraints:
      senses: [vision, touch, audio, depth, proprioception]
      objects: [red, green]
      words: [touch, red, green]
    caregiver:
      # §5.12.1 "a red one and a green one, simultaneously placed in different locations" (no
      # untested place asked for: the iCub's 19 reachable places are used up by now)
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {say: {words: touch}}
    end: {max_steps: 1}
  - name: "hearing 'red'"
    mode: play
    constraints:
      senses: [vision, touch, audio, depth, proprioception]
      objects: [red, green]
      words: [touch, red, green]
    caregiver:
      # §5.12.1 "a red one and a green one, simultaneously placed in different locations" (no
      # untested place asked for: the iCub's 19 reachable places are used up by now)
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {say: {words: red}}
    end: {max_steps: 1}
  - name: "hearing 'touch red'"
    mode: play
    constraints:
      senses: [vision, touch, audio, depth, proprioception]
      objects: [red, green]
      words: [touch, red, green]
    caregiver:
      # §5.12.1 "a red one and a green one, simultaneously placed in different locations" (no
      # untested place asked for: the iCub's 19 reachable places are used up by now)
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {say: {words: touch red}}
    end: {max_steps: 1}
  - name: "hearing 'touch green'"
    mode: play
    constraints:
      senses: [vision, touch, audio, depth, proprioception]
      objects: [red, green]
      words: [touch, red, green]
    caregiver:
      # §5.12.1 "a red one and a green one, simultaneously placed in different locations" (no
      # untested place asked for: the iCub's 19 reachable places are used up by now)
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {say: {words: touch green}}
    end: {max_steps: 1}
