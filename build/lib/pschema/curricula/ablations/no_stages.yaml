# Exp. 3 scenario 3 (§5.4.3): no staged learning; all stages collapse into one with the union
# of their constraints and every caregiver rule, budget the sum of theirs.
collapse_stages: true
