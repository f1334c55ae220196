# Constraint-release timing (appendix A.3): the elbow constraint lifted late, after 1200
# babbles of the shoulder alone. Arm babbling has a fixed budget of 2000 babbles in every
# release_elbow_* variant.
stages:
  "reaching, elbow constrained":
    end: {saturation: null, max_steps: 1200}
  "reaching, elbow released":
    end: {saturation: null, max_steps: 800}
