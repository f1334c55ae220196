# Exp. 3 scenario 3 (thesis §5.4.3) at the scale of the thesis's simulator: the same
# curriculum as exp03_scenario3.yaml on an Adept layout with about 100 reachable fields
# (the thesis reports 19,244 schemas; our default layout has 52 reachable fields, 5,442 schemas).
# A finer joint grid (7 degrees: 196 arm configurations, docs/BODY.md) and smaller visual fields
# (6 px) give 100 reachable fields with seed 0. The block is moved after every babbling round
# of 196 steps, until it has been in every reachable field. A benchmark of decision speed at
# thesis scale (bench/bench_decision.py thesis), not a reproduction of a thesis table.
id: exp03_scenario3_thesis_scale
description: "Exp. 3 scenario 3 at thesis scale: ~100 reachable fields, no stages, generalisation on"
seed: 0
robot:
  scene: adept
  perception: rendered
  params: {object_fields: true, grid_step_deg: 7, field_radius_px: 6}
  objects: [blue]
stages:
  - name: learning without stages
    constraints:
      senses: [vision, touch, proprioception]
      objects: [blue]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      - when: {every: 196}
        do: {move: {object: blue, at: random_unused, region: reachable}}
    end:
      caregiver_exhausted: true   # the block has been in every reachable field
      max_steps: 30000
