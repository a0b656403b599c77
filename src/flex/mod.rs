//! Flexible bodies: planar Euler-Bernoulli beam finite elements, Craig-Bampton reduction (paper
//! Eqs. (1)-(5)), floating-frame inertia invariants, geometric stiffening and superelement import.
