# The control for the language experiments (Exp. 8-11, §5.9-5.12): the same curriculum, the
# caregiver says the same things at the same moments (so every random draw is the same), but
# the robot hears no word. An effect that appears here too is not the words'.
no_words: true
