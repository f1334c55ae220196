stages:
  "learning to tuch":
    end: {max_steps: 5}
