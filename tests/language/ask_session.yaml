# A person asks the iCub (docs/LANGUAGE.md, docs/LIVE.md): two blocks are named in two
# languages by scripted stages (observe mode: the memory is fed stimuli, as in Exp. 10), then
# the person places a block and asks what it is called, what a word is in the other language
# and what the robot is doing.
id: ask_session
seed: 0
robot:
  scene: icub
  perception: state
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
stages:
  - name: naming red (xx)
    mode: observe
    lang: xx
    constraints: {senses: [vision, audio, depth], objects: [red], words: [zorb]}
    caregiver:
      - {when: {stage_start: true}, do: {place: {object: red, at: random, region: unreachable}}}
      - {when: {stage_start: true}, do: {say: {words: zorb}}}
      - {when: {every: 1}, do: {move: {object: red, at: random, region: reachable}}}
      - {when: {every: 1}, do: {say: {words: zorb}}}
    end: {max_steps: 4}
  - name: naming green (yy)
    mode: observe
    constraints: {senses: [vision, audio, depth], objects: [green], words: [quil, vand]}
    caregiver:
      - {when: {stage_start: true}, do: {place: {object: green, at: random, region: unreachable}}}
      - {when: {stage_start: true}, do: {say: {words: quil, lang: yy}}}
      - {when: {every: 1}, do: {move: {object: green, at: random, region: reachable}}}
      - {when: {every: 1}, do: {say: {words: quil, lang: yy}}}
    end: {max_steps: 4}
  - name: naming red (yy)
    mode: observe
    lang: yy
    constraints: {senses: [vision, audio, depth], objects: [red], words: [vand]}
    caregiver:
      - {when: {stage_start: true}, do: {place: {object: red, at: random, region: reachable}}}
      - {when: {stage_start: true}, do: {say: {words: vand}}}
      - {when: {every: 1}, do: {move: {object: red, at: random, region: any}}}
      - {when: {every: 1}, do: {say: {words: vand}}}
    end: {max_steps: 4}
  - name: asking
    mode: observe
    caregiver: interactive
    constraints: {senses: [vision, audio, depth], objects: [red, green, blue]}
    end: {max_steps: 5}
