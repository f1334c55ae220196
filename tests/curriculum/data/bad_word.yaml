id: bad_word
robot:
  scene: icub
stages:
  - name: one
    constraints:
      words: [yes, no]
