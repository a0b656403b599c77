//! breaker layer (see DESIGN section 3).
