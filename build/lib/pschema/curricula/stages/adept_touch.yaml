# Adept, Exp. 1 (§5.2): an object is introduced and moved to two or three further reachable
# positions (§5.4.1) until a generalised touching schema (Fig. 5.3) is formed.
name: learning to touch
mode: play
constraints:
  senses: [vision, touch, proprioception]
  objects: [blue]
caregiver:
  - when: {stage_start: true}
    do: {place: {object: blue, at: random_unused, region: reachable}}
  - when: {after_action: {schema: touching}}
    do: {move: {object: blue, at: random_unused, region: reachable}}
end:
  condition: {generalised_schema: {action: target, count: 1}}
  max_steps: 30
