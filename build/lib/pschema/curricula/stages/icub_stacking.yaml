# Exp. 12 (§5.13): one object in an unused place; once it is grasped a second object appears;
# when the robot holds the first over the second the caregiver says 'drop' (associated with
# releasing in initial learning), the robot releases and discovers 'stacked' (Fig. 5.44).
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
    # near-2, where the progression (icub_stacking.yaml) put it: at some places the hand
    # hovering with a held block is seen at another gaze position, a surprise whose novelty
    # outweighs the word
    do: {place: {object: red, at: near-2, region: reachable}}
    times: 1
  - when: {holds_above: {held: blue, over: red}}
    do: {say: {words: drop}}
    times: 1
end:
  condition: {observed: {type: stacked}}
  max_steps: 40
