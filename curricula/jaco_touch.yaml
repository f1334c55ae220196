# A Kinova Jaco (scenes/jaco: dm_control's MJCF arm + hand from the installed dm-control package,
# composed with our table, blocks and overhead camera) learns to touch with the Adept's stage
# fragments: initial learning of every joint configuration, then Exp. 1 (§5.2): an object moved
# to "two or three further positions" (§5.4.1), as adept_progression's touch stage.
#
# As LCAS says (§2.2), the touch stage ends when learning in it has saturated (no schema created
# or generalised for 20 steps) or on its budget, never on the generalised touching schema it is
# measured by (the fragment's `condition:` end is switched off, as in adept_progression.yaml).
# The budget (`max_steps`) is an input, a safety cap set by the babble budgets' rule (docs/BODY.md
# "Babble budgets"): twice the slowest saturation among seeds 0-19 with no cap in reach
# (max_steps 1000), rounded up to ten steps: the touch stage saturated after 32-86 steps -> 180.
id: jaco_touch
description: "Kinova Jaco (dm-control model): initial learning -> touch (the Adept's stages)"
seed: 0
robot:
  scene: jaco
  perception: rendered
  objects: [blue, red]
stages:
  - include: stages/adept_initial_learning.yaml
  - include: stages/adept_touch.yaml
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      # §5.4.1: "the object will then be moved into two or three further positions"
      - when: {after_action: {schema: touching}}
        do: {move: {object: blue, at: random_unused, region: reachable}}
        times: 2
    end: {condition: null, saturation: {window: 20}, max_steps: 180}
