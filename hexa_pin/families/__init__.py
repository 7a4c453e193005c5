"""Robot families: each its analytic model, its xacro and its design type (the Delta here)."""
