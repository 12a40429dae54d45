"""The policy wing: the Q-network, its checkpoints, the policies and the registry of them by name.

Inference lives here and imports neither the trainer nor SUMO, so the service can load it alone.
"""
