# A Kinova Jaco (scenes/jaco: dm_control's MJCF from the installed dm-control package) through
# the iCub's progression with only the robot changed, as planar3_stacking: initial learning,
# touch, grasp and stack (§5.2, §5.5, §5.13). The Jaco here has no pointing plane and no stereo,
# so the iCub's pointing stage is left out. Initial learning is the iCub's: 'drop' is spoken at
# each release, the scaffolding the stacking stage relies on (§5.13, Fig. 5.42).
#
# As LCAS says (§2.2) and as icub_stacking.yaml, every stage after initial learning ends when
# learning in it has saturated (no schema created or generalised for 20 steps) or on its budget,
# never on the schema it is measured by (the fragments' `condition:` ends are switched off). The
# Jaco keeps the fragments' surveyed spots (`random_unused`): like the Adept it perceives visual
# fields and has no gaze to reach along (docs/REPRODUCTION.md). The budgets (`max_steps`) are
# inputs, safety caps set by the babble budgets' rule (docs/BODY.md "Babble budgets"): twice the
# slowest saturation among seeds 0-19 with no cap in reach (max_steps 1000), rounded up to ten
# steps. Seeds 0-19 saturated touch after 37-54 steps, grasp after 31-82, stacking after 25-33
# -> budgets 110, 170, 70 (the iCub's 40/60/60 ended the Jaco's touch stage on 19 of 20 seeds).
id: jaco_stacking
description: "Kinova Jaco (dm-control model): initial learning -> touch -> grasp -> stack (the iCub's stages)"
seed: 0
robot:
  scene: jaco
  perception: rendered
  objects: [blue, red, green]
stages:
  - include: stages/icub_initial_learning.yaml
    end: {max_steps: 200}
  - include: stages/icub_touch.yaml
    end: {condition: null, saturation: {window: 20}, max_steps: 110}
  - include: stages/icub_grasp.yaml
    end: {condition: null, saturation: {window: 20}, max_steps: 170}
  - include: stages/icub_stacking.yaml
    end: {condition: null, saturation: {window: 20}, max_steps: 70}
