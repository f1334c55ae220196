# Exp. 10 (§5.11): the memory is fed stimuli (observe mode, the robot does not act): a red
# object shown in a number of different places, each time with the word 'red'.
name: naming red
mode: observe
constraints:
  senses: [vision, audio, depth]
  objects: [red]
  words: [red]
caregiver:
  - when: {every: 1}
    do: {move: {object: red, at: random_unused, region: any}}
  - when: {every: 1}
    do: {say: {words: red}}
end: {max_steps: 5}
