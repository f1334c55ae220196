# Exp. 8 (§5.9) on the iCub: the word 'touch' is said while the robot touches an object at a
# new place (its first two touches), so that it is associated with the generalised touching
# schema; Exp. 11 then uses it in sentences.
name: learning the verb touch
mode: play
constraints:
  senses: [vision, touch, audio, depth, proprioception]
  objects: [blue]
  words: [touch]
caregiver:
  - when: {stage_start: true}
    do: {place: {object: blue, at: random_unused, region: reachable}}
  - when: {after_action: {schema: touching}}
    do: {say: {words: touch}}
    times: 2
end: {max_steps: 6}
