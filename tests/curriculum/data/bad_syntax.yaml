id: bad_syntax
robot:
  scene: icub
  objects: [blue, red
stages: []
