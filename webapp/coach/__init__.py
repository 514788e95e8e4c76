"""The coach channel: message checks, the GC-operator's queue, and the SPL coach-message listener."""
