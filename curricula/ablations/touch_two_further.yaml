# Issue 23: the iCub's touch stage (icub_stacking.yaml, icub_official_stacking.yaml) with the
# touched red moved once more after it is touched: two further positions after blue's, §5.4.1's
# experimenter moving the touched object "into two or three further positions" (Exp. 3 scenario
# 1, the Adept's; its touch stage moves the block twice). The curricula's own reading is §5.2's
# for the iCub, new objects placed once each (blue, then red: Table 5.2's two placements).
# Measured (docs/REPRODUCTION.md, "The touch stage's places"): touching generalises within the
# touch stage on more seeds (the hand over red at a gaze cell's far edge is seen one cell further,
# and a third example generalises with blue's), but the longer touch stage changes how the
# robot's boredom falls later, and grasping then generalises in the pointing stage on more seeds.
stages:
  "learning to touch":
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_place, region: reachable}}
      - when: {after_action: {schema: touching, new_schema: true}}
        do: {remove: {object: blue}}
        times: 1
      - when: {after_action: {schema: touching, new_schema: true}}
        do: {place: {object: red, at: random_place, region: reachable}}
        times: 1
      - when: {robot_touches: red}
        do: {move: {object: red, at: random_place, region: reachable}}
        times: 1
