"""The tolerances of the MuJoCo checks, in a module light to import: verify's parser and
report read them without loading MuJoCo, Pinocchio or SciPy's transforms."""

#: Relative (Frobenius) agreement required between the reduced M of MuJoCo or Pinocchio and
#: the analytic M. The three are exact computations of one quantity; only double rounding,
#: amplified by G_d⁻¹ near singularities, separates them (~1e-15 observed at workspace poses).
#: 1e-8 leaves margin for ill-conditioned poses while still catching any missing inertia term
#: (the smallest, the rod spin the paper's model leaves out, is ~2e-6 of M).
MJCF_REL_TOL = 1e-8

#: Analytic τ vs MuJoCo's reduced inverse dynamics, relative, at poses away from the
#: singularities (`hexa_pin.checks.poses.sample_poses`, verify's: parallel measure >= 1e-3):
#: both exact, the null space through G_d⁻¹ adds the rounding of its conditioning; observed
#: up to 1.9e-11. Nearer a parallel singularity it grows as 1/measure (2.5e-9 at 1.4e-8,
#: where the analytic τ and Pinocchio's still agree to 3e-13).
MUJOCO_DYNAMICS_TOL = 1e-9
