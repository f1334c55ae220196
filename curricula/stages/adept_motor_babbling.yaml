# Adept motor babbling (§2.3.1, appendix A.1 'PSchema 2011' §IV.F, §V.A): vision constrained,
# the robot exercises its joint configurations; "initially very basic schemas are created with
# no context, representing only actions". The stage ends when it stops creating schemas (the
# plateau of the 2011 paper's Fig. 3).
name: motor babbling
mode: play
constraints:
  senses: [touch, proprioception]
  objects: []
end:
  saturation: {no_new_schema_for: 20}
  max_steps: 400
