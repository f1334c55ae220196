# The official iCub (scenes/icub_official: icub-models' URDF, its real arm kinematics) develops
# from a 'new born' state to touching (thesis §5.15, Table 5.4's first stages): eye, head and
# arm babbling on its own arm (constraints lifted eye -> head -> arm, appendix A.3), initial
# learning (§5.1.2), touching (Exp. 1).
#
# The babble stages' budgets (`max_steps`) are inputs: safety caps, not ends (§2.2; the thesis
# sets no budget), each set by the rule of icub_official_stacking.yaml: twice the slowest
# saturation among seeds 0-19 with no cap in reach, rounded up to a thousand babbles
# (`bench/babble_saturation.py --rule`; docs/BODY.md "Babble budgets"). The arm stages keep our
# iCub's saturation window (300): seeds 0-19 saturate at 945-2293 (elbow constrained) and
# 350-2087 (elbow free) babbles -> 5000 each (before: 1500 and 3000; seeds 0, 1, 3, 5 and 17
# ran to the first, seed 2's eye stage to its 3000). The eye and head stages are the stacking
# curriculum's: 7000 and 4000.
id: icub_official_touch
description: "official iCub (icub-models URDF): babbling -> initial learning -> touch"
seed: 0
robot:
  scene: icub_official
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
stages:
  - include: stages/icub_babble_eyes.yaml
    end: {max_steps: 7000}
  - include: stages/icub_babble_head.yaml
    end: {max_steps: 4000}
  - include: stages/icub_babble_arm.yaml
    end: {max_steps: 5000}
  - include: stages/icub_babble_arm_elbow.yaml
    end: {max_steps: 5000}
  - include: stages/icub_initial_learning.yaml
  - include: stages/icub_touch.yaml
