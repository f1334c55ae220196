# iCub sensorimotor development, 3: reaching by babbling with the elbow constrained (held
# bent); hand regard links the gaze cell the hand is seen in to the arm configuration.
name: reaching, elbow constrained
mode: babble
babble: {map: arm}
constraints:
  senses: [vision, proprioception]
  joints: [eyes, head, shoulder]
  objects: []
end:
  saturation: {map_growth: {window: 300}}
  max_steps: 1500
