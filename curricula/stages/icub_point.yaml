# iCub, Exp. 2 (§5.3.2): a green object out of reach, then a red one elsewhere out of reach
# ("a few additional examples with different objects in different locations"). Reaching
# towards it (pointing) makes the caregiver fetch it into reach — to the same place each time
# (Fig. 5.9/5.10: both arrive at "14, 76.12"), chosen the first time among the unused reachable
# places — so the generalised pointing schema (Fig. 5.10) predicts that arrival place.
name: learning to point
mode: play
constraints:
  senses: [vision, touch, depth, proprioception]
  objects: [green, red]
caregiver:
  - when: {stage_start: true}
    do: {place: {object: green, at: random_unused, region: unreachable}}
  - when: {robot_points_at_unreachable: true}
    do: {fetch: {to: random_unused, region: reachable, same_place: true}}
  - when: {after_action: {schema: pointing}}
    do: {remove: {object: green}}
    times: 1
  - when: {after_action: {schema: pointing}}
    do: {place: {object: red, at: random_unused, region: unreachable}}
    times: 1
end:
  condition: {generalised_schema: {action: target, count: 1}}
  max_steps: 30
