# §6.2.3 extension: a working memory of 3 observations, raised by 2 at each stage habituation.
agent:
  working_memory: 3
  working_memory_growth: 2
