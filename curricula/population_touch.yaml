# Populations (appendix A.1's further work, docs/POPULATIONS.md): what one robot teaches
# another. The iCub learns to touch (Exp. 1), hears a word while it touches (Exp. 8, 'touch'),
# and is shown two blocks with their names (Exp. 10, 'red', 'green'); the last stage puts both
# blocks on the table, the scene in which its words are then used to command it (Exp. 11,
# pschema.report.population). Generation 0 is taught by these scripted rules; with
# `caregiver: {robot: memory.json}` (what `pschema generations` adds) a developed robot
# carries out the same rules, saying its own words for what it sees the learner do and what
# it shows (pschema/run/robot_caregiver.py).
id: population_touch
description: "Populations: touching, its word and two names, taught by a script or a robot"
seed: 0
robot:
  scene: icub
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
stages:
  - include: stages/icub_initial_learning.yaml
  - include: stages/icub_touch.yaml
  - include: stages/icub_verb_touch.yaml
  - include: stages/icub_name_red.yaml
  - include: stages/icub_name_green.yaml
  - name: two blocks
    mode: observe
    constraints:
      senses: [vision, depth]
      objects: [red, green]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: reachable}}
    end: {max_steps: 1}
