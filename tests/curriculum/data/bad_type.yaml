id: bad_type
seed: zero
robot:
  scene: icub
stages:
  - name: one
