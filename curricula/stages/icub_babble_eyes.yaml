# iCub sensorimotor development, 1 (§4.2.2, appendix A.3): eye saccades. Only the eyes move;
# a stimulus seen on the retina is linked to the eye movement that fixates it (fields of 5 px
# made by babbling, corrected on error when the map has saturated).
name: eye saccades
mode: babble
babble: {map: eye}
constraints:
  senses: [vision, proprioception]
  joints: [eyes]
  objects: []
end:
  saturation: {map_growth: {window: 200, fields_below: 3}}
  max_steps: 3000
