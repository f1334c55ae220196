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
  # a safety cap, an input (docs/BODY.md "Babble budgets"): 2 x the slowest saturation of
  # curricula/icub_stacking.yaml over seeds 0-19 with no cap in reach (1451-3452 babbles),
  # rounded up to 1000
  max_steps: 7000
