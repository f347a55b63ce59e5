"""`pigeon-swarm spy`, a live view of the LCM channels and the swarm: the model of what was heard
(model, channels, swarm), the listener that feeds it (listener) and the terminal view (view)."""
