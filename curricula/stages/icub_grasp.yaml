# iCub, Exp. 4 (§5.5): an object in a place never used before; the robot plays (touching, then
# grasping when the touching schema's excitation has dropped) until it holds it, then a second
# object in another new place, until the generalised grasping schema (Fig. 5.14) exists.
name: learning to grasp
mode: play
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
