# Exp. 9 (§5.10): every utterance may carry noise words ('this is touch'). Sets the noise
# probability on every `say` rule; rules without noise words get the words below.
caregiver_noise:
  probability: 0.5
  words: [this, is]
