"""The linearisation of a plant FMU at a trim point from its exact
directional derivatives (A, B, C, D), its modes, and the closed loop with
the controller; the command is heli_cosim.cli.linearize.

The FMU's attitude states are a quaternion q whose norm is a redundant
direction (pulled back to 1 at 1/s, heli::so3::QUATERNION_NORM_RATE). The
linearisation is reduced to a minimal attitude: three small body-frame
rotation angles δθ, q = q0 ⊗ (1, δθ/2); the norm mode (eigenvalue −1/s,
decoupled from everything else) is discarded by that reduction
(`reduction`). A, B, C, D are over [p, v, δθ, ω, further states]; the
FMU-coordinate matrices are kept too (A_fmu, ..., `plant`).

The closed loop (`closed_loop`): the controller (Model Exchange,
reference = 2, hover at p_hover) and the plant, connected by name, at their
joint equilibrium with σ̂ held (the adaptive law (15) only grows |σ̂| while
ϑ_f ≠ 0 and has no equilibrium inside its bound at hover: σ̂ is a parameter
of the linearisation, 0 by default). The closed loop's A is exact too:
the controller's directional derivatives along the exact tangent
directions of the plant's outputs.

Its modes (`modes`), the root locus over a plant parameter (`sweep`,
`plot`) and the matrices' files (`files`) build on these. FMI 2.0 and 3.0
FMUs alike (operating_point.OperatingPoint)."""
