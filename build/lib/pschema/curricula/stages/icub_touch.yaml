# iCub, Exp. 1 (§5.2) with depth (§5.3.2, Fig. 5.7): a blue object, then a red one in another
# place, until the generalised touching schema 'reachable obj $a at $x,$y' exists.
name: learning to touch
mode: play
constraints:
  senses: [vision, touch, depth, proprioception]
  objects: [blue, red]
caregiver:
  - when: {stage_start: true}
    do: {place: {object: blue, at: random_unused, region: reachable}}
  - when: {after_action: {schema: touching, new_schema: true}}
    do: {remove: {object: blue}}
    times: 1
  - when: {after_action: {schema: touching, new_schema: true}}
    do: {place: {object: red, at: random_unused, region: reachable}}
    times: 1
end:
  condition: {generalised_schema: {action: target, count: 1}}
  max_steps: 30
