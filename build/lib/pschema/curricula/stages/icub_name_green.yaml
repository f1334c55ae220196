# Exp. 10 (§5.11): the memory is fed stimuli (observe mode, the robot does not act): a green
# object shown in a number of different places, each time with the word 'green'.
name: naming green
mode: observe
constraints:
  senses: [vision, audio, depth]
  objects: [green]
  words: [green]
caregiver:
  - when: {every: 1}
    do: {move: {object: green, at: random_unused, region: any}}
  - when: {every: 1}
    do: {say: {words: green}}
end: {max_steps: 5}
