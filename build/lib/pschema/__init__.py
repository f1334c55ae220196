"""pschema: a developmental-robotics experiment runner re-implementing PSchema (Sheldon)."""

__version__ = "0.1.0"
