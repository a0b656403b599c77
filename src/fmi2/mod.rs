//! fmi2 layer (see DESIGN section 3).
