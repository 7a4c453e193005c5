"""The analytic model checked against independent engines: Pinocchio's closed chain (`verify`,
`margins`, `motion`), MuJoCo and Pinocchio's MJCF parser (`mjcf_agreement`), finite differences.
"""
