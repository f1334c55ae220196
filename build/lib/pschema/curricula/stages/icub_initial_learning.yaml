# iCub initial learning (§5.1.2): every reach the SMC supplies, plus press, grasp and release,
# with no objects present. As in §5.13, the word 'drop' is spoken whenever a releasing action
# is chosen, so later stages (Exp. 12) can use it as scaffolding.
include: initial_learning.yaml
constraints:
  senses: [vision, touch, audio, proprioception]
  objects: []
  words: [drop]
caregiver:
  - when: {after_action: {kind: release}}
    do: {say: {words: drop}}
end: {all_actions_tried: true, max_steps: 100}
