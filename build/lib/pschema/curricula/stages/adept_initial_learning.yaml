# Adept initial learning (§5.1.1): every joint configuration in 10-degree increments, seen
# with no objects present, so the finger's visual field is learnt for each one.
include: initial_learning.yaml
constraints:
  senses: [vision, touch, proprioception]
  objects: []
end: {all_actions_tried: true, max_steps: 200}
