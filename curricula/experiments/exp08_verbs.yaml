# Experiment 8 (§5.9), Adept: learning and responding to a verb. From the end of Exp. 1, an
# object is placed at an untested position; as the robot reaches for it the caregiver says
# 'touch' (peak a, Fig. 5.30). The robot plays until the object bores it, then hears 'touch'
# again and returns to touching (peak b). The object is moved to another untested place
# without a word (line c); once the robot is bored again 'touch' directs it back (peak d).
# The caregiver watches the robot, never the clock: "the operator once again waits until the
# robot is no longer interested in the object" (§5.9) is the robot turning to another schema
# after repeating one (`turned_away`, §3.4.1 boredom), not an excitation level fitted to the
# run. Each stage's max_steps is only a budget.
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
      # "an object is then placed in a previously untested position"
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      # (a) "when the robot reaches for the object a human operator says the word 'touch'"
      - when: {robot_touches: blue}
        do: {say: {words: touch}}
        times: 1
      # (b) "left to play ... until the excitation ... drops sufficiently": bored, 'touch'
      - when: {turned_away: true}   # bored: it turned to another schema (§3.4.1)
        do: {say: {words: touch}}
        times: 1
    end: {max_steps: 30}
  # (c) "the block is then placed in another previously untested location" (no word)
  - name: the verb at a new place
    mode: play
    constraints:
      senses: [vision, touch, audio, proprioception]
      objects: [blue]
      words: [touch]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      # (d) "the operator once again waits until the robot is no longer interested"
      - when: {turned_away: true}   # bored: it turned to another schema (§3.4.1)
        do: {say: {words: touch}}
        times: 1
    end: {max_steps: 30}
