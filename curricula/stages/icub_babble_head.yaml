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
  max_steps: 4000
