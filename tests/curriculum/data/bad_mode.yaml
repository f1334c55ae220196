id: bad_mode
robot:
  scene: icub
stages:
  - name: one
    mode: plya
