name: broken fragment
mode: play
end:
  max_steps: many
