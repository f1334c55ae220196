# iCub, Exp. 2 (§5.3.2): a green object out of reach, then a red one elsewhere out of reach.
# Reaching towards it (pointing) makes the caregiver fetch it to the same reachable place each
# time (near-10), so the generalised pointing schema (Fig. 5.10) predicts that arrival place.
# The far places are chosen so that neither shares a gaze coordinate with the arrival place.
name: learning to point
mode: play
constraints:
  senses: [vision, touch, depth, proprioception]
  objects: [green, red]
caregiver:
  - when: {stage_start: true}
    do: {place: {object: green, at: far-5, region: unreachable}}
  - when: {robot_points_at_unreachable: true}
    do: {fetch: {to: near-10}}
  - when: {after_action: {schema: pointing}}
    do: {remove: {object: green}}
    times: 1
  - when: {after_action: {schema: pointing}}
    do: {place: {object: red, at: far-12, region: unreachable}}
    times: 1
end:
  condition: {generalised_schema: {action: target, count: 1}}
  max_steps: 30
