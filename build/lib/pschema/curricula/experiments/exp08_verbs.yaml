# Experiment 8 (§5.9), Adept: learning and responding to a verb. From the end of Exp. 1, an
# object is placed at an untested position; as the robot reaches for it the caregiver says
# 'touch' (peak a, Fig. 5.30). The robot plays until the object bores it, then hears 'touch'
# again and returns to touching (peak b). The object is moved to another untested place
# without a word (line c); once the robot is bored again 'touch' directs it back (peak d).
id: exp08_verbs
description: "Exp. 8: learning and responding to verbs (Adept)"
seed: 0
robot:
  scene: adept
  perception: rendered
  objects: [blue, red]
stages:
  - include: ../stages/adept_initial_learning.yaml
  - include: ../stages/adept_touch.yaml
  - name: learning the verb touch
    mode: play
    constraints:
      senses: [vision, touch, audio, proprioception]
      objects: [blue]
      words: [touch]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      # (a) the first reach towards the object
      - when: {robot_touches: blue}
        do: {say: {words: touch}}
        times: 1
      # (b) once the robot has turned to other schemas
      - when: {step: 15}
        do: {say: {words: touch}}
      # (c) a new untested place, no words
      - when: {step: 20}
        do: {move: {object: blue, at: random_unused, region: reachable}}
      # (d)
      - when: {step: 30}
        do: {say: {words: touch}}
    end: {max_steps: 36}
