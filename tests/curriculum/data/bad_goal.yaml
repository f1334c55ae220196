id: bad_goal
robot:
  scene: icub
  objects: [blue]
stages:
  - name: reach it
    mode: goal
    goals:
      - [{type: holdign, props: {id: 3}}]
