# §6.2.1 extension (Alg. 9): drop pre-conditions that are never needed.
agent:
  drop_preconditions: true
