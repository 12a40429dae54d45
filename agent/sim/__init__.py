"""Simulators behind one gymnasium interface: ours (batched numpy) and SUMO's."""
