id: bad_duplicate
robot:
  scene: icub
  objects: [blue]
robot:
  scene: adept
stages:
  - name: one
