# Exp. 10 (§5.11): the memory is fed stimuli (observe mode, the robot does not act): a red
# object "presented in a number of different locations", each time with the word 'red'.
# The first place is out of reach and the others within it, so that the places differ in
# reachability as well as in position: Alg. 8 then keeps only what every example shares
# (colour and id, Fig. 5.33-5.34) whatever places the draws give.
name: naming red
mode: observe
constraints:
  senses: [vision, audio, depth]
  objects: [red]
  words: [red]
caregiver:
  - when: {stage_start: true}
    do: {place: {object: red, at: random_unused, region: unreachable}}
  - when: {stage_start: true}
    do: {say: {words: red}}
  - when: {every: 1}
    do: {move: {object: red, at: random_unused, region: reachable}}
  - when: {every: 1}
    do: {say: {words: red}}
end: {max_steps: 5}
