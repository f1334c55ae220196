# an ablation with a typo'd key
agent:
  generalisaton: false
