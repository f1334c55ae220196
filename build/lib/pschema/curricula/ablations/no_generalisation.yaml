# Exp. 3 scenario 2 (§5.4.2): the same curriculum with generalisation disabled.
agent:
  generalisation: false
