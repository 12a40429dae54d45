"""The learning wing: Double DQN and the training loop over any gymnasium vector env."""
