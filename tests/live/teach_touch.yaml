# A person teaches the iCub the verb 'touch' (docs/LIVE.md; the scripted counterpart is
# curricula/stages/icub_verb_touch.yaml and Exp. 8, §5.9): after initial learning and
# learning to touch (scripted), the person puts the blue block at a new place within reach,
# says 'touch' while the robot touches it, and says it again once the robot is bored.
id: teach_touch
seed: 0
robot:
  scene: icub
  perception: state
  objects: [blue, red]
stages:
  - include: pschema:stages/icub_initial_learning.yaml
  - include: pschema:stages/icub_touch.yaml
  - name: teaching touch
    mode: play
    caregiver: interactive
    constraints:
      senses: [vision, touch, audio, depth, proprioception]
      actions: [reach]
      objects: [blue]
      words: [touch]
    end: {max_steps: 60}
