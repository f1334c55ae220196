"""Recognising others' acts from camera frames (§6.2.5): image features and a classifier
trained on frames the schema memory tagged (docs/OBSERVING.md). Uses OpenCV and scikit-learn;
the agent never imports it."""
