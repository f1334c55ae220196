id: bad_include
robot:
  scene: icub
stages:
  - include: bad_fragment.yaml
