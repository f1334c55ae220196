id: bad_key
robot:
  scene: icub
stages:
  - name: one
    end:
      max_step: 10
