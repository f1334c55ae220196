agent: {generalisation: false}
stages:
  "learning to touch":
    end: {max_steps: 50}
