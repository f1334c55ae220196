"""A classifier of others' acts, trained on frames the schema memory tagged (§6.2.5).

scikit-learn's logistic regression on :mod:`pschema.vision.features` (standardised): a few
hundred numbers per frame and a few dozen frames per run, so a linear model trains in
milliseconds, deterministically, and saves as plain JSON (its coefficients) beside the memory;
predicting needs only NumPy. A small network would need a deep-learning install and many more
frames than a developmental run yields, for a visual distinction this simple.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pschema.vision.features import GRID, HALF, N_FEATURES, png_features

FORMAT = "pschema-act-classifier"
VERSION = 1


@dataclass(frozen=True)
class ActClassifier:
    """A fitted linear classifier: frame -> the action kind of the interpreting schema."""

    classes: tuple[str, ...]
    mean: np.ndarray
    scale: np.ndarray
    coef: np.ndarray  # (classes or 1, features)
    intercept: np.ndarray
    trained_on: int

    def scores(self, x: np.ndarray) -> np.ndarray:
        z = (np.atleast_2d(x) - self.mean) / self.scale
        return z @ self.coef.T + self.intercept  # type: ignore[no-any-return]

    def predict_features(self, x: np.ndarray) -> list[str]:
        s = self.scores(x)
        if s.shape[1] == 1:  # binary: one decision function, positive -> the second class
            return [self.classes[int(v > 0)] for v in s[:, 0]]
        return [self.classes[int(i)] for i in np.argmax(s, axis=1)]

    def predict(self, png: bytes) -> str:
        return self.predict_features(png_features(png))[0]

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT, "version": VERSION,
            "features": {"kind": "palm-centred masks", "half": HALF, "grid": GRID,
                         "n": N_FEATURES},
            "classes": list(self.classes), "trained_on": self.trained_on,
            "mean": self.mean.tolist(), "scale": self.scale.tolist(),
            "coef": self.coef.tolist(), "intercept": self.intercept.tolist(),
        }

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> ActClassifier:
        if data.get("format") != FORMAT or data.get("version") != VERSION:
            raise ValueError(f"not a {FORMAT} v{VERSION} file")
        return cls(tuple(data["classes"]), np.array(data["mean"]), np.array(data["scale"]),
                   np.array(data["coef"]), np.array(data["intercept"]), int(data["trained_on"]))


def fit(x: np.ndarray, y: Sequence[str], seed: int = 0) -> ActClassifier:
    """Fit on feature rows ``x`` and labels ``y`` (at least two classes)."""
    from sklearn.linear_model import LogisticRegression
    from sklearn.preprocessing import StandardScaler

    scaler = StandardScaler().fit(x)
    scale = np.where(scaler.scale_ > 0, scaler.scale_, 1.0)
    model = LogisticRegression(max_iter=1000, C=1.0, random_state=seed)
    model.fit((x - scaler.mean_) / scale, list(y))
    return ActClassifier(tuple(str(c) for c in model.classes_), scaler.mean_.copy(), scale,
                         model.coef_.copy(), model.intercept_.copy(), len(y))


def train(tagged: Sequence[tuple[bytes, str]], seed: int = 0) -> ActClassifier:
    """Train on (PNG frame, action kind) pairs: the frames the memory tagged."""
    x = np.stack([png_features(png) for png, _ in tagged])
    return fit(x, [k for _, k in tagged], seed)


def save(clf: ActClassifier, path: Path) -> None:
    path.write_text(json.dumps(clf.to_json(), indent=1) + "\n")


def load(path: Path) -> ActClassifier:
    return ActClassifier.from_json(json.loads(Path(path).read_text()))
