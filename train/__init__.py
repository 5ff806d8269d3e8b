"""Training and evaluation of agents on WaveGlider-v0 (stable-baselines3).

Not part of the installed ``waveglider`` package: run from the repository root, e.g.
``python -m train.main`` (train the default agents, evaluate, print the table) or
``python -m train.evaluate --out DIR`` (re-evaluate the committed models).
"""
