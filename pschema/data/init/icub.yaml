# A curriculum written by `pschema init` for the iCub. Run it from this folder with
#
#     pschema run curriculum.yaml                       # camera images + OpenCV blobs
#     pschema run curriculum.yaml --perception state    # no OpenGL needed, faster
#     pschema validate curriculum.yaml --print          # the fully resolved curriculum
#
# A curriculum is a robot and a list of LCAS stages run in order; each stage constrains what
# the robot senses and does, says what the scripted caregiver does and when, and when the
# stage ends. `pschema list stages|curricula|ablations|scenes` shows what pschema ships.
id: my_icub_touch
description: "iCub: initial learning, then learning to touch two blocks"
seed: 0
robot:
  scene: icub                 # a shipped scene (pschema list scenes)
  perception: rendered        # rendered | state
  params: {depth: true, forget_after: 0.0}   # depth: near / far; forget_after: how long (sim s) an unseen block is remembered
  objects: [blue, red]        # blocks used (the scene has blue, red, green; orange, purple once listed in params.objects)
stages:
  # 1. A stage from the shipped library: every movement tried once with no object present.
  #    `pschema:` means the shipped library; a plain `stages/x.yaml` is looked up next to
  #    this file first. Keys written beside `include:` override the fragment's.
  - include: pschema:stages/icub_initial_learning.yaml
    end: {all_actions_tried: true, max_steps: 100}

  # 2. A stage written out in full: learning to touch. The caregiver puts a blue block where
  #    the robot can reach it; once touching it made a new schema, the blue block goes and a
  #    red one appears elsewhere, so touching generalises over objects and places.
  - name: learning to touch
    mode: play                # play: the robot explores; goal: it pursues given goals
    constraints:
      senses: [vision, touch, depth, proprioception]
      objects: [blue, red]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      - when: {after_action: {schema: touching, new_schema: true}}
        do: {remove: {object: blue}}
        times: 1
      - when: {after_action: {schema: touching, new_schema: true}}
        do: {place: {object: red, at: random_unused, region: reachable}}
        times: 1
    end:
      condition: {generalised_schema: {action: target, count: 1}}
      max_steps: 30
