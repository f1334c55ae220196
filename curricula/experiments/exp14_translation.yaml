# Experiment 14 (§6.2.4, docs/LANGUAGE.md): a second language through the same associations.
# A memory developed on the iCub (initial learning, touch) hears the names of three blocks and a
# word for every block, first in one language (lang: en), then, in other stages, at other
# places and in another order, in a second (lang: cy). No sentence pairs the two languages.
# Then the caregiver asks: what is this called (in each language), what is X in L (with the
# blocks in view), and what the word for every block is in the other language with one block
# in view — answered from the memory (/agent/answer), through what is present.
# The names are arbitrary tokens: pschema.report.translation also runs this with other lists.
id: exp14_translation
description: "Exp. 14: naming and translation through experience (iCub, two languages)"
seed: 0
robot:
  scene: icub
  perception: rendered
  params: {depth: true, forget_after: 0.0}
  objects: [blue, red, green]
stages:
  - include: ../stages/icub_initial_learning.yaml
  - include: ../stages/icub_touch.yaml
  - name: "en: apple"
    mode: observe
    lang: en
    constraints:
      senses: [vision, audio, depth]
      objects: [red]
      words: [apple]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: unreachable}}
      - when: {stage_start: true}
        do: {say: {words: apple}}
      - when: {every: 1}
        do: {move: {object: red, at: random, region: reachable}}
      - when: {every: 1}
        do: {say: {words: apple}}
    end: {max_steps: 6}
  - name: "en: pear"
    mode: observe
    lang: en
    constraints:
      senses: [vision, audio, depth]
      objects: [green]
      words: [pear]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: unreachable}}
      - when: {stage_start: true}
        do: {say: {words: pear}}
      - when: {every: 1}
        do: {move: {object: green, at: random, region: reachable}}
      - when: {every: 1}
        do: {say: {words: pear}}
    end: {max_steps: 6}
  - name: "en: plum"
    mode: observe
    lang: en
    constraints:
      senses: [vision, audio, depth]
      objects: [blue]
      words: [plum]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random, region: unreachable}}
      - when: {stage_start: true}
        do: {say: {words: plum}}
      - when: {every: 1}
        do: {move: {object: blue, at: random, region: reachable}}
      - when: {every: 1}
        do: {say: {words: plum}}
    end: {max_steps: 6}
  - name: "en: fruit"
    mode: observe
    lang: en
    constraints:
      senses: [vision, audio, depth]
      objects: [blue, red, green]
      words: [fruit]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {say: {words: fruit}}
      - when: {step: 1}
        do: {remove: {object: red}}
      - when: {step: 1}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {step: 1}
        do: {say: {words: fruit}}
      - when: {step: 2}
        do: {remove: {object: green}}
      - when: {step: 2}
        do: {place: {object: blue, at: random, region: reachable}}
      - when: {step: 2}
        do: {say: {words: fruit}}
      - when: {step: 3}
        do: {remove: {object: blue}}
      - when: {step: 3}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {step: 3}
        do: {say: {words: fruit}}
      - when: {step: 4}
        do: {remove: {object: red}}
      - when: {step: 4}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {step: 4}
        do: {say: {words: fruit}}
      - when: {step: 5}
        do: {remove: {object: green}}
      - when: {step: 5}
        do: {place: {object: blue, at: random, region: reachable}}
      - when: {step: 5}
        do: {say: {words: fruit}}
      - when: {step: 6}
        do: {remove: {object: blue}}
      - when: {step: 6}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {step: 6}
        do: {say: {words: fruit}}
      - when: {step: 7}
        do: {remove: {object: red}}
      - when: {step: 7}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {step: 7}
        do: {say: {words: fruit}}
      - when: {step: 8}
        do: {remove: {object: green}}
      - when: {step: 8}
        do: {place: {object: blue, at: random, region: reachable}}
      - when: {step: 8}
        do: {say: {words: fruit}}
    end: {max_steps: 9}
  - name: "cy: ffrwyth"
    mode: observe
    lang: cy
    constraints:
      senses: [vision, audio, depth]
      objects: [blue, red, green]
      words: [ffrwyth]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {say: {words: ffrwyth}}
      - when: {step: 1}
        do: {remove: {object: green}}
      - when: {step: 1}
        do: {place: {object: blue, at: random, region: reachable}}
      - when: {step: 1}
        do: {say: {words: ffrwyth}}
      - when: {step: 2}
        do: {remove: {object: blue}}
      - when: {step: 2}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {step: 2}
        do: {say: {words: ffrwyth}}
      - when: {step: 3}
        do: {remove: {object: red}}
      - when: {step: 3}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {step: 3}
        do: {say: {words: ffrwyth}}
      - when: {step: 4}
        do: {remove: {object: green}}
      - when: {step: 4}
        do: {place: {object: blue, at: random, region: reachable}}
      - when: {step: 4}
        do: {say: {words: ffrwyth}}
      - when: {step: 5}
        do: {remove: {object: blue}}
      - when: {step: 5}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {step: 5}
        do: {say: {words: ffrwyth}}
      - when: {step: 6}
        do: {remove: {object: red}}
      - when: {step: 6}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {step: 6}
        do: {say: {words: ffrwyth}}
      - when: {step: 7}
        do: {remove: {object: green}}
      - when: {step: 7}
        do: {place: {object: blue, at: random, region: reachable}}
      - when: {step: 7}
        do: {say: {words: ffrwyth}}
      - when: {step: 8}
        do: {remove: {object: blue}}
      - when: {step: 8}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {step: 8}
        do: {say: {words: ffrwyth}}
    end: {max_steps: 9}
  - name: "cy: eirinen"
    mode: observe
    lang: cy
    constraints:
      senses: [vision, audio, depth]
      objects: [blue]
      words: [eirinen]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random, region: unreachable}}
      - when: {stage_start: true}
        do: {say: {words: eirinen}}
      - when: {every: 1}
        do: {move: {object: blue, at: random, region: reachable}}
      - when: {every: 1}
        do: {say: {words: eirinen}}
    end: {max_steps: 6}
  - name: "cy: afal"
    mode: observe
    lang: cy
    constraints:
      senses: [vision, audio, depth]
      objects: [red]
      words: [afal]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: unreachable}}
      - when: {stage_start: true}
        do: {say: {words: afal}}
      - when: {every: 1}
        do: {move: {object: red, at: random, region: reachable}}
      - when: {every: 1}
        do: {say: {words: afal}}
    end: {max_steps: 6}
  - name: "cy: gellygen"
    mode: observe
    lang: cy
    constraints:
      senses: [vision, audio, depth]
      objects: [green]
      words: [gellygen]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: unreachable}}
      - when: {stage_start: true}
        do: {say: {words: gellygen}}
      - when: {every: 1}
        do: {move: {object: green, at: random, region: reachable}}
      - when: {every: 1}
        do: {say: {words: gellygen}}
    end: {max_steps: 6}
  - name: "asking 1"
    mode: observe
    constraints:
      senses: [vision, audio, depth]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random, region: any}}
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: any}}
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: any}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: red, lang: en}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: red, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: green, lang: en}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: green, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: blue, lang: en}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: blue, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: apple, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: afal, word_lang: cy, lang: en}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: pear, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: gellygen, word_lang: cy, lang: en}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: plum, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: eirinen, word_lang: cy, lang: en}}
    end: {max_steps: 1}
  - name: "asking 2"
    mode: observe
    constraints:
      senses: [vision, audio, depth]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random, region: any}}
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: any}}
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: any}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: red, lang: en}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: red, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: green, lang: en}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: green, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: blue, lang: en}}
      - when: {stage_start: true}
        do: {ask: {question: name, object: blue, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: apple, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: afal, word_lang: cy, lang: en}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: pear, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: gellygen, word_lang: cy, lang: en}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: plum, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: eirinen, word_lang: cy, lang: en}}
    end: {max_steps: 1}
  - name: "in context 1: green"
    mode: observe
    constraints:
      senses: [vision, audio, depth]
      objects: [green]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: fruit, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: ffrwyth, word_lang: cy, lang: en}}
    end: {max_steps: 1}
  - name: "in context 1: red"
    mode: observe
    constraints:
      senses: [vision, audio, depth]
      objects: [red]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: fruit, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: ffrwyth, word_lang: cy, lang: en}}
    end: {max_steps: 1}
  - name: "in context 1: blue"
    mode: observe
    constraints:
      senses: [vision, audio, depth]
      objects: [blue]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: fruit, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: ffrwyth, word_lang: cy, lang: en}}
    end: {max_steps: 1}
  - name: "in context 2: blue"
    mode: observe
    constraints:
      senses: [vision, audio, depth]
      objects: [blue]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: fruit, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: ffrwyth, word_lang: cy, lang: en}}
    end: {max_steps: 1}
  - name: "in context 2: green"
    mode: observe
    constraints:
      senses: [vision, audio, depth]
      objects: [green]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: green, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: fruit, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: ffrwyth, word_lang: cy, lang: en}}
    end: {max_steps: 1}
  - name: "in context 2: red"
    mode: observe
    constraints:
      senses: [vision, audio, depth]
      objects: [red]
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: red, at: random, region: reachable}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: fruit, word_lang: en, lang: cy}}
      - when: {stage_start: true}
        do: {ask: {question: translate, word: ffrwyth, word_lang: cy, lang: en}}
    end: {max_steps: 1}
