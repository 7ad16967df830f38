"""Loop closure: one damped step rule for one pose, stacks of poses and continuation along paths and grid lines."""
