# Every decision the thesis does not state, turned to the thesis-literal reading
# (docs/ALGORITHMS.md, "Switches"): what the reproduction gives without our readings.
mechanism:
  lift_booleans: true         # Alg. 6 lifts `reachable` like any value
  self_excites: true          # Alg. 1 loops over every observation of the world state
  held_is_body: false         # a held block is an object like any other
  activations: executions     # Alg. 1: "number of times this schema has been executed"
  keep_relations: false       # not in Alg. 3-7
  ties: first                 # "the schema with the highest excitation" found by a scan
  raised_reach: line_of_sight # §4.2.3 "along a given gaze direction"
  hand_when_holding: own_blob  # §4.2.2 the hand's own colour blob, holding or not
  vision_order: babble        # appendix A.1: vision lifted while babbling goes on
  spot_survey: at_effector    # §5.2 the hand's own place, unchecked
  words_while_acting: schema_and_observations  # §3.2.4's two mechanisms for every word heard
