# iCub sensorimotor development, 2: the head constraint is lifted; head movements with the
# eyes still give the gaze space that combines eye and head (appendix A.3). It runs to
# saturation (the budget is only a safety net); the map is learnt and logged but perception
# reads the eye map at the rest head pose (docs/REPRODUCTION.md, Table 5.4).
name: head movements
mode: babble
babble: {map: head}
constraints:
  senses: [vision, proprioception]
  joints: [eyes, head]
  objects: []
end:
  saturation: {map_growth: {window: 200, fields_below: 3}}
  # a safety cap, an input (docs/BODY.md "Babble budgets"): 2 x the slowest saturation of
  # curricula/icub_stacking.yaml over seeds 0-19 with no cap in reach (1634-3074 babbles),
  # rounded up to 1000
  max_steps: 7000
