"""Semi-active optimum (docs/equations.md): offline optimal control of the MR damper's current
with the road known in advance, the physical limit no causal controller can pass."""
