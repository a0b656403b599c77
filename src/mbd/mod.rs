//! Planar rigid-flexible multibody engine with variable topology (paper Eqs. (6)-(9)): bodies, joints,
//! force elements, unilateral contacts, the generalized-alpha integrator with events.
