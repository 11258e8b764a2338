"""The compute processes."""
