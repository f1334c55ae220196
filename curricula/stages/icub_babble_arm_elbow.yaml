# iCub sensorimotor development, 4: the elbow constraint is lifted; the reach map grows to
# the cells only a bent or straightened elbow reaches, then every cell is linked to a reach.
name: reaching, elbow released
mode: babble
babble: {map: arm}
constraints:
  senses: [vision, proprioception]
  joints: [eyes, head, shoulder, elbow]
  objects: []
end:
  saturation: {map_growth: {window: 300}}
  # a safety cap, an input (docs/BODY.md "Babble budgets"): 2 x the slowest saturation of
  # curricula/icub_stacking.yaml over seeds 0-19 with no cap in reach (507-1539 babbles),
  # rounded up to 1000
  max_steps: 4000
