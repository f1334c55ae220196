# Exp. 12 (§5.13): "a single object being placed in the robot's work area in a previously
# unused location"; once it is grasped "a second object is then introduced in a new location";
# "when the robot holds the first object over the second we say the word 'drop'" (associated
# with releasing in initial learning); the robot releases and discovers 'stacked' (Fig. 5.44).
name: stacking objects
mode: play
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
  - when: {holds_above: {held: blue, over: red}}
    do: {say: {words: drop}}
    times: 1
end:
  condition: {observed: {type: stacked}}
  max_steps: 40
