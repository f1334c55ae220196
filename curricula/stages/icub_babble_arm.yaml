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
  # a safety cap, an input (docs/BODY.md "Babble budgets"): 2 x the slowest saturation of
  # curricula/icub_stacking.yaml over seeds 0-19 with no cap in reach (868-1900 babbles),
  # rounded up to 1000
  max_steps: 4000
