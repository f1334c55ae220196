# Experiment 10 (§5.11): learning nouns and adjectives. A memory developed on the iCub (touch,
# point with depth, grasp) is fed stimuli: a red object in several places with 'red', then a
# green one with 'green' (Fig. 5.33-5.34); then objects inside the reachable space with 'near'
# and outside it with 'far' (Fig. 5.35-5.36). Alg. 8 generalises each association so only the
# colour and id (for names) or the reachability (for near/far) stay concrete.
id: exp10_nouns_adjectives
description: "Exp. 10: learning nouns and adjectives (iCub memory, fed stimuli)"
seed: 0
robot:
  scene: icub
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
stages:
  - include: ../stages/icub_initial_learning.yaml
  - include: ../stages/icub_touch.yaml
  - include: ../stages/icub_point.yaml
  - include: ../stages/icub_grasp.yaml
  - include: ../stages/icub_name_red.yaml
  - include: ../stages/icub_name_green.yaml
  - name: near
    mode: observe
    constraints:
      senses: [vision, audio, depth]
      objects: [blue, red]
      words: [near]
    caregiver:
      - when: {every: 1}
        do: {move: {object: blue, at: random_unused, region: reachable}}
      - when: {every: 1}
        do: {move: {object: red, at: random_unused, region: reachable}}
      - when: {every: 1}
        do: {say: {words: near}}
    end: {max_steps: 4}
  - name: far
    mode: observe
    constraints:
      senses: [vision, audio, depth]
      objects: [green, red]
      words: [far]
    caregiver:
      - when: {every: 1}
        do: {move: {object: green, at: random_unused, region: unreachable}}
      - when: {every: 1}
        do: {move: {object: red, at: random_unused, region: unreachable}}
      - when: {every: 1}
        do: {say: {words: far}}
    end: {max_steps: 4}
