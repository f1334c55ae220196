# Adept initial learning (§5.1.1) as vision mapping: the vision constraint is lifted and each
# babbled motor schema is exercised again; the finger's visual field becomes its post-condition
# (pschema.agent.develop), so the number of schemas stays level (the 2011 paper's Fig. 3).
name: initial learning
mode: babble
babble: {map: vision}
constraints:
  senses: [vision, touch, proprioception]
  objects: []
end: {all_actions_tried: true, max_steps: 200}
