# Adept, Exp. 2 (§5.3.1): the object is offered in every far field in turn; reaching towards
# it (pointing) makes the caregiver fetch it into reach. With random, non-contiguous visual
# fields each pointing field is learnt as a specific counter-example to touching.
name: learning to point
mode: play
constraints:
  senses: [vision, touch, proprioception]
  objects: [blue]
caregiver:
  - when: {stage_start: true}
    do: {place: {object: blue, at: random_unused, region: unreachable}}
  - when: {robot_points_at_unreachable: true}
    do: {fetch: {to: random, region: reachable}}
  - when: {after_action: {schema: pointing}}
    do: {move: {object: blue, at: random_unused, region: unreachable}}
end:
  caregiver_exhausted: true
  max_steps: 60
