"""The exceptions anv1's environments raise when used out of order.

Each is gymnasium's own error and a RuntimeError, so code written for gymnasium (which catches
``gymnasium.error.ResetNeeded``) and plain Python code (which catches RuntimeError) both see it.
"""
import gymnasium.error


class ResetNeeded(gymnasium.error.ResetNeeded, RuntimeError):
    """step() or render() before the first reset(), or after an episode ended without a reset()."""


class ClosedEnvironmentError(gymnasium.error.ClosedEnvironmentError, RuntimeError):
    """reset(), step() or render() after close()."""
