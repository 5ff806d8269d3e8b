"""Training and evaluation of agents on every WaveGlider id (stable-baselines3), and the
classical controllers they are measured against.

Not part of the installed ``waveglider`` package: run from the repository root, e.g.
``python -m train.main`` (evaluate the committed models and baselines on every id, train a
short budget, print the tables) or ``python -m train.evaluate --out DIR`` (re-evaluate the
committed models).
"""
