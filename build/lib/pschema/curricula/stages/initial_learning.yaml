# Initial learning (§5.1): the robot exercises its basic movements with no objects present,
# populating its memory with their results before any experiment.
name: initial learning
mode: play
constraints:
  senses: [vision, proprioception]
  objects: []
end:
  all_actions_tried: true
  max_steps: 500
