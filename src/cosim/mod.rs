//! cosim layer (see DESIGN section 3).
