"""LCM messages: the registry of the lcm-gen types by fingerprint and their decoding (types), the
sender and sequence number of a message (sender), the LCM event-log reader and writer (event_log)
and the plain-text formatting of decoded values (formatting)."""
