//! physics layer (see DESIGN section 3).
