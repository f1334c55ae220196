name: initial learning
mode: play
constraints:
  senses: [vision, proprioception]
  objects: []
end:
  all_actions_tried: true
  max_steps: 500
