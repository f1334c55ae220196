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
  max_steps: 3000
