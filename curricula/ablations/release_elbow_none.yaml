# Constraint-release timing (appendix A.3): no elbow constraint — the arm babbles with every
# joint free from the start (the "reaching, elbow constrained" stage frees the elbow too).
# Arm babbling has a fixed budget of 2000 babbles in every release_elbow_* variant.
stages:
  "reaching, elbow constrained":
    constraints: {joints: [eyes, head, shoulder, elbow]}
    end: {saturation: null, max_steps: 1}
  "reaching, elbow released":
    end: {saturation: null, max_steps: 1999}
