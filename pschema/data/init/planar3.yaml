# A curriculum written by `pschema init` for planar3, a three-joint arm that is data only
# (scenes/planar3: scene.xml + robot.yaml, docs/ROBOTS.md). Run it from this folder with
#
#     pschema run curriculum.yaml                       # camera images + OpenCV blobs
#     pschema run curriculum.yaml --perception state    # no OpenGL needed, faster
#     pschema validate curriculum.yaml --print          # the fully resolved curriculum
#
# A curriculum is a robot and a list of LCAS stages run in order; each stage constrains what
# the robot senses and does, says what the scripted caregiver does and when, and when the
# stage ends. `pschema list stages|curricula|ablations|scenes` shows what pschema ships.
id: my_planar3_touch
description: "planar3: initial learning, then learning to touch a block"
seed: 0
robot:
  scene: planar3              # a shipped scene (pschema list scenes)
  perception: rendered        # rendered | state
  objects: [blue]             # blocks used (the scene has blue, red, green; orange, purple once listed in params.objects)
stages:
  # 1. A stage from the shipped library: every joint configuration tried once with no object
  #    present. `pschema:` means the shipped library; a plain `stages/x.yaml` is looked up
  #    next to this file first. Keys written beside `include:` override the fragment's.
  - include: pschema:stages/adept_initial_learning.yaml
    end: {all_actions_tried: true, max_steps: 200}

  # 2. A stage written out in full: learning to touch. The caregiver puts a blue block where
  #    the arm can reach it and moves it after every touch, so touching generalises over places.
  - name: learning to touch
    mode: play                # play: the robot explores; goal: it pursues given goals
    constraints:
      senses: [vision, touch, proprioception]
      objects: [blue]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      - when: {after_action: {schema: touching}}
        do: {move: {object: blue, at: random_unused, region: reachable}}
    end:
      condition: {generalised_schema: {action: target, count: 1}}
      max_steps: 30
