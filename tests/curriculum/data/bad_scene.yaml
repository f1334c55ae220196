id: bad_scene
robot:
  scene: icubb
stages:
  - name: one
